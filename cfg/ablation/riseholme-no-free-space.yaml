# Ablation of the real-traverse configuration: no free-space beams (the likelihood scores only
# the returns, as before frontend labelling.free_beams; docs/likelihood.md, "Free space").
base: ../riseholme.yaml
frontend:
  labelling:
    free_beams: 0
