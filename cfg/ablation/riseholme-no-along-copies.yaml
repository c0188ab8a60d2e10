# Ablation of the real-traverse configuration: moves across the rows on GPS evidence, but no
# copies one vine spacing along the rows.
base: ../riseholme.yaml
hypotheses:
  fraction: 0
