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

likelihood: {}          # the map's likelihood options (docs/likelihood.md)

filter:
  particles_min: 80
  particles_max: 500

motion: {}
init: {}
recovery: {}
