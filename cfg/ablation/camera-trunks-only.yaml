# Ablation of the camera configuration: trunks only (the paper's ablation 3): pole masks are
# ignored, their beams stay background.
base: ../camera.yaml
frontend:
  labelling:
    classes: trunk
