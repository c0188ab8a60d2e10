# stress-gps-bias.yaml driven from the other end (paper-reverse.yaml with paper 2's gm GPS).
name: stress-gps-bias-reverse
layout: layout-riseholme.yaml
frame_rate: 3.4
world:
  weeds_per_m2: 0.5
  foliage_per_m: 4
  headland_objects: 6
  missing_vines: 0.03
trajectory:
  corridors: inner
  direction: reverse
  speed: 0.6
  turn_speed: 0.4
  headland_extension: 1.5
gps:
  model: gm
odometry:
  scale_error: 0.01
  heading_drift_deg_per_m: 0.1
