# The wrong-row start (stress-wrong-row.yaml) with paper 2's biased GPS (stress-gps-bias.yaml):
# after the 40 s offset the fixes still drift by a bias correlated over ~30 s.
name: stress-wrong-row-gps-bias
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
gps:
  model: gm
  offsets:
    - {start: 0, duration: 40, across: 2.5}
