# Ablation of the real-traverse configuration: point landmarks only. The beams against the
# walls weigh nothing (all class weights 0), the detected trunk/post centres against the
# surveyed points decide, with the weight the base gives them. N_sem of the GPS weight still
# counts the scan's semantic beams (alpha_per_particle: false in the base).
base: ../riseholme.yaml
likelihood:
  weight_pole: 0
  weight_trunk: 0
  weight_background: 0
