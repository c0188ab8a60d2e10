# Ablation of the camera configuration: poles only (the paper's ablation 2): trunk masks are
# ignored, their beams stay background.
base: ../camera.yaml
frontend:
  labelling:
    classes: pole
