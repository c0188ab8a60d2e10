# Ablation of the real-traverse configuration: trunks only (the paper's ablation 3). Pole
# detections are ignored as if never detected: their beams stay background and the
# point-landmark term sees only trunks (frontend labelling.classes, docs/frontend.md).
base: ../riseholme.yaml
frontend:
  labelling:
    classes: trunk
