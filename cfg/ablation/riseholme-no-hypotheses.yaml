# Ablation of the real-traverse configuration: no aliasing hypotheses (no shifted copies).
base: ../riseholme.yaml
hypotheses:
  fraction: 0
