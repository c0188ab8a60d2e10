# Kidnapping: the robot is carried 20 m further along the path at 120 s (odometry sees
# nothing), and stops and reverses on the way.
name: stress-kidnap
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
events:
  - {type: stop, at: 60, duration: 8}
  - {type: reverse, at: 90, distance: 3}
  - {type: kidnap, at: 120, jump: 20}
gps: {model: "iid:2.0"}
