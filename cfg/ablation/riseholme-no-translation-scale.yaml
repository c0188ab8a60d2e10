base: ../riseholme.yaml
# The filter without the translation scale (true / odometry distance fixed at 1).
motion:
  translation_scale_prior_sigma: 0
