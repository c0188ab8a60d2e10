# Wrong-row start: for the first 40 s the GPS is offset by one row spacing across the rows,
# so a filter initialised from the GPS starts in the neighbouring corridor.
name: stress-wrong-row
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
gps:
  model: "iid:2.0"
  offsets:
    - {start: 0, duration: 40, across: 2.5}
