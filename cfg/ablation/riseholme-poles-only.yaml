# Ablation of the real-traverse configuration: poles only (the paper's ablation 2). Trunk
# detections are ignored as if never detected: their beams stay background and the
# point-landmark term sees only poles (frontend labelling.classes, docs/frontend.md).
base: ../riseholme.yaml
frontend:
  labelling:
    classes: pole
