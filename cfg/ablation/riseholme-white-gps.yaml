# Ablation of the real-traverse configuration: the GPS taken as white noise (independent
# fixes of the stated sigma), not as white noise plus a Gauss-Markov bias.
base: ../riseholme.yaml
gps:
  bias_sigma: 0
