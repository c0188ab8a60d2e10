# Ablation of the real-traverse configuration: copies along the rows, but no move across the
# rows on the accumulated GPS evidence (a set in the wrong corridor stays there).
base: ../riseholme.yaml
hypotheses:
  across_rows: false
