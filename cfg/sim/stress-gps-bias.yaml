# The paper-like traverse (paper.yaml; its trajectory, frame rate and odometry are the defaults)
# with paper 2's GPS: white noise 1.0 m + a Gauss-Markov bias of 1.0 m (tau 30 s) + rare
# heavy-tailed outliers. The bias stays over half a row spacing for tens of seconds at a time,
# pointing at the neighbouring corridor while the rows look the same.
name: stress-gps-bias
layout: layout-riseholme.yaml
world: {weeds_per_m2: 0.5, foliage_per_m: 4, headland_objects: 6, missing_vines: 0.03}
gps: {model: gm}
