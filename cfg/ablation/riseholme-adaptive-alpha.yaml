# Ablation of the real-traverse configuration: eq. (7)'s GPS weight alpha from the number of
# semantic beams (K = 4, the paper's) instead of the static alpha = 0.5.
base: ../riseholme.yaml
likelihood:
  adaptive_alpha: true
  alpha_K: 4
  alpha_per_particle: false
