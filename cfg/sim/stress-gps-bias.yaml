# The paper-like traverse with paper 2's GPS: white noise 1.0 m + a Gauss-Markov bias of 1.0 m
# (tau 30 s) + rare heavy-tailed outliers. The bias stays over half a row spacing for tens of
# seconds at a time, pointing at the neighbouring corridor while the rows look the same.
name: stress-gps-bias
layout: layout-riseholme.yaml
frame_rate: 3.4
world:
  weeds_per_m2: 0.5
  foliage_per_m: 4
  headland_objects: 6
  missing_vines: 0.03
trajectory:
  corridors: inner
  direction: forward
  speed: 0.6
  turn_speed: 0.4
  headland_extension: 1.5
gps:
  model: gm
odometry:
  scale_error: 0.01
  heading_drift_deg_per_m: 0.1
