# stress-gps-bias.yaml driven from the other end (paper-reverse.yaml with paper 2's gm GPS).
name: stress-gps-bias-reverse
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
trajectory: {direction: reverse}
gps: {model: gm}
