# Ablation of the camera configuration: no background beams.
base: ../camera.yaml
likelihood:
  use_background: false
