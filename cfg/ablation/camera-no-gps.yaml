# Ablation of the camera configuration (simulated recordings): no GPS in the filter
# ("semantics only", the paper's ablation 1): log L = log p_obs. The GPS still initialises
# the particles; re-seeding around the GPS and the corridor shadow copies are off.
base: ../camera.yaml
likelihood:
  use_gps: false
recovery:
  enabled: false
aliasing:
  fraction: 0
