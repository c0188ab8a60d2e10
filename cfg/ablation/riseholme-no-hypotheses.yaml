# Ablation of the real-traverse configuration: no aliasing hypotheses (no copies along the rows,
# no moves across them and no turning round on GPS evidence).
base: ../riseholme.yaml
hypotheses:
  fraction: 0
  across_rows: false
  reversal: false
