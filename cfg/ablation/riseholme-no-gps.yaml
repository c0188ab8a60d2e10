# Ablation of the real-traverse configuration: no GPS in the filter ("semantics only",
# the paper's ablation 1): log L = log p_obs. The GPS still initialises the particles (the
# first fix and the heading from the first metres), since nothing else can; re-seeding around
# the GPS and the corridor shadow copies (which only the GPS can choose between) are off.
# Only the changed keys are here: everything else comes from the base (docs/results.md).
base: ../riseholme.yaml
likelihood:
  use_gps: false
recovery:
  enabled: false
aliasing:
  fraction: 0
