# Ablation of the real-traverse configuration: a static GPS weight alpha = 0.5 instead of
# eq. (7)'s alpha from the number of semantic beams.
base: ../riseholme.yaml
likelihood:
  adaptive_alpha: false
  static_alpha: 0.5
