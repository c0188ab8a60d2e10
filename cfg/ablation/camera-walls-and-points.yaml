# Ablation of the camera configuration (walls only, as the paper): walls and point landmarks,
# the detected landmark centres also scored against the surveyed points.
base: ../camera.yaml
likelihood:
  landmark_weight: 3.0
