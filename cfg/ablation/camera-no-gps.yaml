# Ablation of the camera configuration (simulated recordings): no GPS in the filter
# ("semantics only", the paper's ablation 1): log L = log p_obs. The GPS still initialises
# the particles.
base: ../camera.yaml
likelihood:
  use_gps: false
