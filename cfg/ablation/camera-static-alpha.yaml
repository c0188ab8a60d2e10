# Ablation of the camera configuration: a static GPS weight alpha = 0.5 instead of eq. (7).
base: ../camera.yaml
likelihood:
  adaptive_alpha: false
  static_alpha: 0.5
