# Ablation of the real-traverse configuration: no GPS in the filter ("semantics only",
# the paper's ablation 1): log L = log p_obs. The GPS still initialises the particles (the
# first fix), since nothing else can; the aliasing copies keep their source's weight (there
# is no GPS bias to price them).
# Only the changed keys are here: everything else comes from the base (docs/results.md).
base: ../riseholme.yaml
likelihood:
  use_gps: false
