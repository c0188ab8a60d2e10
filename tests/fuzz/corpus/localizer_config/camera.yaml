# spf localize with camera semantics (RGB-D instance masks + depth -> BEV landmarks -> labelled
# LiDAR beams), tuned on the simulated paper-like traverse with the paper's GPS (i.i.d., 2 m
# CEP); the paper's own values are cfg/paper.yaml, a GPS biased over tens of seconds wants
# cfg/camera-gps-bias.yaml (the GPS bias modelled). The simulated rawlogs (spf simulate) carry the masks. Every key is
# documented in docs/localization.md.

frontend:
  type: camera
  masks:
    source: rawlog      # masks in the rawlog (CObservation3DRangeScan::pixelLabels); png | yolo
  projection:           # pinhole bearing of the mask centroid (docs/frontend.md)
    depth_percentile: 50 # median depth under the mask: the minimum is the front surface minus noise
    surface_to_centre: 0.03 # [m] median depth of a cylinder ~0.87 r in front of its centre (r ~ 0.035 m)
  labelling:
    max_range: 5.0       # [m] the paper's 5 m
    semantic_radius: 0.5 # R_sem [m]
    max_background_beams: 120
  hold_s: 0.5           # [s] camera landmarks carried forward by odometry between camera frames

likelihood:             # eqs. (3)-(7)
  sigma_obs: 0.1
  range_error_cap: 0.5
  lambda_h: 0.5
  lambda_m: 0.5
  max_range: 5.0
  adaptive_alpha: false # a static GPS weight: eq. (7) measured worse here (docs/localization.md)
  static_alpha: 0.5
  alpha_K: 4            # eq. (7), with adaptive_alpha: true (cfg/ablation/camera-adaptive-alpha.yaml)
  alpha_min: 0.05
  alpha_max: 0.95
  alpha_per_particle: false
  landmark_weight: 1.0  # detected trunk/post centres against the surveyed points (along-track)
  landmark_match_class: true # posts against posts, trunks against trunks: no vine-spacing aliasing
  obs_scale: 2          # a scan weighs like two beams (eq. 4: one): the walls hold the heading
filter: {}
motion: {}
gps:
  bias_sigma: 0         # the paper's GPS: independent fixes (i.i.d. noise of 2.0 m CEP)
hypotheses: {}
