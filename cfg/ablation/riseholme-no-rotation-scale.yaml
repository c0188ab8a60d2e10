base: ../riseholme.yaml
# The filter without the rotation scale (true / odometry heading change fixed at 1).
motion:
  rotation_scale_prior: 1.0
  rotation_scale_prior_sigma: 0
  rotation_scale_walk: 0
