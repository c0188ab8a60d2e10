# A 60 s GPS outage in the middle of the traverse (no fixes at all).
name: stress-gps-outage
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
gps:
  model: "iid:2.0"
  outages:
    - {start: 150, duration: 60}
