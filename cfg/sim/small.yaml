# Small and fast (tests): 3 rows, the first corridor, a headland turn and part of the second,
# some clutter, every sensor, a stop and a reverse.
name: small
layout: layout-small.yaml
frame_rate: 3.4
world:
  weeds_per_m2: 0.3
  foliage_per_m: 2
  headland_objects: 2
  missing_vines: 0.1
trajectory:
  corridors: inner
  direction: forward
  speed: 0.8
  turn_speed: 0.5
  max_duration: 25
events:
  - {type: stop, at: 4.0, duration: 2.0}
  - {type: reverse, at: 10.0, distance: 1.0}
camera:
  every: 2
gps:
  model: gm
survey:
  noise_sigma: 0.01
