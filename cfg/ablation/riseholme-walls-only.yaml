# Ablation of the real-traverse configuration: semantic walls only (the point-landmark term
# off, as in the paper).
base: ../riseholme.yaml
likelihood:
  landmark_weight: 0
