# Ablation of the camera configuration (walls + point landmarks at weight 1): the detected
# landmark centres weigh 3 against the surveyed points.
base: ../camera.yaml
likelihood:
  landmark_weight: 3.0
