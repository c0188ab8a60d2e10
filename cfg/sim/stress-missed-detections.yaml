# 40 % of the landmark instances are missed by the detector.
name: stress-missed-detections
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
camera:
  detection: {miss: 0.4}
gps: {model: "iid:2.0"}
