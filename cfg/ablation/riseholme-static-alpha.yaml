# Ablation of the real-traverse configuration: a static GPS weight alpha = 0.5 instead of
# eq. (7)'s alpha from the number of semantic beams. 0.5 is close to the adaptive alpha's
# average on this traverse (measured mean 0.57, median 0.53 over the steps of a base run),
# so the ablation tests the adaptation, not a different overall GPS weight.
base: ../riseholme.yaml
likelihood:
  adaptive_alpha: false
  static_alpha: 0.5
