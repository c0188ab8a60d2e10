# Summer: a dense foliage band along every row (40 scatterers per metre at LiDAR and camera
# height), lots of weeds, more false positives.
name: stress-heavy-foliage
layout: layout-riseholme.yaml
world:
  weeds_per_m2: 2.0
  foliage_per_m: 40
  foliage_half_width: 0.35
  headland_objects: 6
  missing_vines: 0.03
camera:
  detection: {false_positives: 1.0}
gps: {model: "iid:2.0"}
