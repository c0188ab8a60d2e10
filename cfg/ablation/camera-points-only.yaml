# Ablation of the camera configuration: point landmarks only. The beams against the walls
# weigh nothing (all class weights 0), the detected landmark centres against the surveyed
# points decide. N_sem of the GPS weight still counts the scan's semantic beams.
base: ../camera.yaml
likelihood:
  landmark_weight: 3.0
  weight_pole: 0
  weight_trunk: 0
  weight_background: 0
