# Ablation of the real-traverse configuration: no turning the set round on the GPS evidence for
# the track driven the other way (a set that settled on the reversed heading stays on it).
base: ../riseholme.yaml
hypotheses:
  reversal: false
