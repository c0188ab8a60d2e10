# Ablation of the camera configuration: the paper's adaptive GPS weight, eq. (7),
# alpha = 1 / (1 + N_sem / K), instead of the configuration's static alpha = 0.5.
base: ../camera.yaml
likelihood:
  adaptive_alpha: true
