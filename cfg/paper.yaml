# spf localize with the paper's defaults and camera semantics (RGB-D instance masks + depth ->
# BEV landmarks -> labelled LiDAR beams), e.g. on simulated recordings (spf simulate), whose
# rawlogs carry the masks. Every key is documented in docs/localization.md.

frontend:
  type: camera
  masks:
    source: rawlog      # masks in the rawlog (CObservation3DRangeScan::pixelLabels); png | yolo
  projection: {}        # min depth under the mask, pinhole bearing (docs/frontend.md)
  labelling:
    max_range: 5.0       # [m] the paper's 5 m
    semantic_radius: 0.5 # R_sem [m]
    max_background_beams: 120
  hold_s: 0.5           # [s] camera landmarks carried forward by odometry between camera frames

likelihood:             # eqs. (3)-(7); the paper's values
  sigma_obs: 0.05
  lambda_h: 4.0
  lambda_m: 4.0
  max_range: 5.0
  alpha_K: 4
  alpha_min: 0.05
  alpha_max: 0.95
filter: {}
motion: {}
gps:
  bias_sigma: 0         # the paper's GPS: independent fixes
hypotheses:
  fraction: 0           # the paper has no aliasing hypotheses
  across_rows: false
  reversal: false
