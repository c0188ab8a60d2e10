# spf localize with camera semantics (RGB-D instance masks + depth -> BEV landmarks -> labelled
# LiDAR beams), tuned on the simulated paper-like traverse with the paper's GPS (i.i.d., 2 m
# CEP); the paper's own values are cfg/paper.yaml, a GPS biased over tens of seconds wants
# cfg/camera-gps-bias.yaml. The simulated rawlogs (spf simulate) carry the masks. Every key is
# documented in docs/localization.md.

frontend:
  type: camera
  masks:
    source: rawlog      # masks in the rawlog (CObservation3DRangeScan::pixelLabels); png | yolo
  projection:           # pinhole bearing of the mask centroid (docs/frontend.md)
    depthPercentile: 50 # median depth under the mask: the minimum is the front surface minus noise
    surfaceToCentre: 0.03 # [m] median depth of a cylinder ~0.87 r in front of its centre (r ~ 0.035 m)
  labelling:
    maxRange: 5.0       # [m] the paper's 5 m
    semanticRadius: 0.5 # R_sem [m]
    maxBackgroundBeams: 120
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

filter:
  particles_min: 80     # the paper: KLD between 80 and 500 particles
  particles_max: 500

motion: {}
init:
  landmarks_after_heading: true # point matches from random headings lock onto an along-row alias
aliasing:
  fraction: 0.05
  across_rows: false    # copies only along the rows: copies across leak into the neighbouring corridor
  corridor_switch: true # corridors change when forgotten GPS evidence says so (docs/localization.md)
  switch_memory_s: 30
  switch_threshold: 5   # [nats] of GPS evidence, fixes taken as independent (the paper's GPS)
recovery:
  window_s: 15          # judge the disagreement over 15 s (a biased GPS drifts over ~30 s)
  median: true          # a few outlying fixes alone must not trigger a re-seeding
  threshold: 4          # median |estimate - fix|^2 / sigma^2 (1.39 when in place)
  corridor_share: 0.5   # half of the re-seeded particles: the set moved by whole corridors
  reverse_fraction: 0.5 # half the re-seeded particles drive the other way (kidnap past a turn)
