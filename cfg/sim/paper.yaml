# Paper-like traverse: a 10-row vineyard like Riseholme, serpentine through every inner
# corridor at about the real robot's speed (~0.6 m/s), frames at 3.4 Hz with LiDAR,
# odometry, GPS (the paper's i.i.d. noise of 2.0 m CEP, section IV) and the RGB-D camera with
# instance masks. stress-gps-bias.yaml is the same traverse with paper 2's biased GPS.
name: paper
layout: layout-riseholme.yaml
frame_rate: 3.4
world:
  weeds_per_m2: 0.5
  foliage_per_m: 4        # late spring
  headland_objects: 6
  missing_vines: 0.03
trajectory:
  corridors: inner
  direction: forward
  speed: 0.6
  turn_speed: 0.4
  headland_extension: 1.5
gps:
  model: "iid:2.0"     # the paper: "random noise corresponding to a 2.0 m CEP"
odometry:
  scale_error: 0.01
  heading_drift_deg_per_m: 0.1
