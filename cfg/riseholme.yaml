# spf localize: the real Riseholme traverse (2D LiDAR, odometry, degraded GPS; no camera).
# Semantics come from the LiDAR itself: trunks and posts detected in each scan, their class
# resolved against the surveyed map around the filter's estimate.
# The filter estimates the odometry's rotation scale and the GPS bias (docs/localization.md).
# Every key is documented in docs/localization.md; omitted keys keep their defaults.

frontend:
  type: lidar
  detector: {}          # TLidarLandmarkDetectorOptions (docs/frontend.md)
  labelling:
    max_range: 4.0       # [m] returns used (the reference code's 4 m)
    semantic_radius: 0.5 # R_sem [m]
    # Evenly spaced subsets of the background returns and of the beams with no return within
    # max_range (free space, docs/likelihood.md). Neighbouring beams see the same thing, so these
    # are a computing budget (docs/localization.md, "Parameters"): halving them from 120 / 240
    # left rh_run1 as it was and made the simulated traverses better.
    max_background_beams: 60
    free_beams: 120
    unknown_class: drop
  map_classifier:
    enabled: true
    gate: 0.5

likelihood:
  sigma_obs: 0.05
  lambda_h: 0.5         # penalties 10 sigma, not 80: a miss must not outweigh everything else
  lambda_m: 0.5
  range_error_cap: 0.5  # a hit far off in range costs no more than a miss
  max_range: 5.0
  adaptive_alpha: false
  static_alpha: 0.5
  landmark_weight: 6.0  # detected trunk/post centres against the surveyed points
  obs_scale: 0.25      # chosen on the first half of rh_run1 (docs/localization.md, "Parameters")

filter:
  # More particles change no model: they lower the Monte Carlo error that decides, run by run,
  # which vine the set enters the first row on and which scales survive the first U-turn.
  # The most the speed target leaves room for (docs/localization.md, "Parameters").
  particles: 1000
  init_particles: 4000
motion:
  # This robot's odometry over-rotates every U-turn, by 1.16-1.45x over its recordings
  # (rh_run1: 1.14-1.25, median 1.18): the true heading change is 0.69-0.86 of the reported one.
  # The prior is centred in that range, wide enough for ground the robot has not been on.
  rotation_scale_prior: 0.78
  rotation_scale_prior_sigma: 0.1
  translation_scale_walk: 0.01  # per sqrt(m): lets a scale that locked early on a wrong value move back
                                # (chosen on the first half of rh_run1, docs/localization.md, "Parameters")
gps: {}                 # white noise + Gauss-Markov bias (paper 2's model), docs/localization.md
