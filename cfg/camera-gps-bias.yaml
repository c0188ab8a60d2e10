# cfg/camera.yaml for recordings whose GPS has a bias correlated over tens of seconds (paper
# 2's model: white 1 m + Gauss-Markov 1 m, tau 30 s), e.g. cfg/sim/stress-gps-bias.yaml.
base: camera.yaml
gps:
  bias_sigma: 1.0
  bias_tau_s: 30
