# 30 % of the landmarks are missing from the survey (taken from the middle of the rows;
# the world still has them), as in the paper-2 ablation.
name: stress-landmarks-removed
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
gps: {model: "iid:2.0"}
survey:
  remove_fraction: 0.3
  remove_middle_only: true
