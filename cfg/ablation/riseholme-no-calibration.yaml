# Ablation of the real-traverse configuration: no odometry calibration in the state (the
# rotation scale fixed at 1, as a filter whose particles carry only a pose).
base: ../riseholme.yaml
motion:
  rotation_scale_prior_sigma: 0
  rotation_scale_walk: 0
