# The paper-like traverse (paper.yaml: its layout, serpentine, camera and the paper's GPS)
# with the real traverse's odometry and LiDAR as riseholme-lidar.yaml models them: odometry
# over-rotating every turn and drifting in heading, a scan plane full of thin clutter, dead
# vines, an inexact survey and an undeclared LiDAR offset.
base: paper.yaml
name: paper-realistic
world:
  weeds_per_m2: 0.5
  foliage_per_m: 12
  foliage_half_width: 0.3
  foliage_radius: [0.003, 0.01]
  headland_objects: 120
  headland_depth: 15
  missing_vines: 0.12
lidar:
  x: 0.1
  mount_known: false
  range_sigma: 0.02
odometry:
  scale_error: 0.05
  heading_scale_error: 0.18
  turn_noise_deg_per_sqrt_rad: 3.0
  heading_drift_deg_per_m: 0.29
  heading_noise_deg_per_sqrt_m: 0.6
survey:
  noise_sigma: 0.06
