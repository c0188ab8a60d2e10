# spf localize: the real Riseholme traverse (2D LiDAR, odometry, degraded GPS; no camera).
# Semantics come from the LiDAR itself: trunks and posts detected in each scan, their class
# resolved against the surveyed map around the filter's estimate.
# Every key is documented in docs/localization.md; omitted keys keep their defaults.

frontend:
  type: lidar
  detector: {}          # TLidarLandmarkDetectorOptions (docs/frontend.md)
  labelling:
    maxRange: 4.0       # [m] returns used (the reference code's 4 m)
    semanticRadius: 0.5 # R_sem [m]
    maxBackgroundBeams: 120
    unknownClass: drop
  map_classifier:
    enabled: true
    gate: 0.5

likelihood:
  sigma_obs: 0.05
  lambda_h: 0.5         # penalties 10 sigma, not 80: a miss must not outweigh everything else
  lambda_m: 0.5
  range_error_cap: 0.5  # a hit far off in range costs no more than a miss
  max_range: 5.0
  alpha_K: 60           # more GPS weight than the paper's K = 4: LiDAR-only classes are weak
  alpha_per_particle: false
  landmark_weight: 6.0  # detected trunk/post centres against the surveyed points

filter:
  particles_min: 80
  particles_max: 500

motion: {}
init:
  heading_align_travel_m: 2.0  # rows look the same both ways: fix the heading from motion early
aliasing:
  log_weight: -10       # corridor copies: only the (drifting) GPS tells corridors apart
  along_log_weight: -3  # along-row copies: row ends and gaps tell them apart
recovery:
  window_s: 15          # the GPS bias drifts over ~30 s: judge the disagreement over longer
  median: true          # heavy-tailed GPS outliers alone must not trigger a re-seeding
  threshold: 4          # median |estimate - fix|^2 / sigma^2 (1.39 when in place)
  corridor_share: 0.5   # half of the re-seeded particles: the set moved by whole corridors
