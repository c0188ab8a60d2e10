# Ablation of the real-traverse configuration: no background beams (only the labelled
# trunk/pole beams, the point-landmark term and the GPS).
base: ../riseholme.yaml
likelihood:
  use_background: false
