base: ../riseholme.yaml
# The filter without its odometry calibration: rotation and translation scale fixed at 1.
motion:
  rotation_scale_prior: 1.0
  rotation_scale_prior_sigma: 0
  rotation_scale_walk: 0
  translation_scale_prior_sigma: 0
