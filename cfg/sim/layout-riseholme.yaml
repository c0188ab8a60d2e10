# A regular block like the Riseholme vineyard (see ../shared/data/riseholme/README.md):
# 10 rows, 16.9 m from first to last post, 2.5 m apart, P-tttt-P-tttt-P-tttt-P
# (12 vines and 4 posts per row, 1.127 m pitch).
rows: 10
row_length: 16.9
row_spacing: 2.5
vine_spacing: 1.1267
post_every: 4
row_bearing_deg: 160   # compass bearing of the rows
curvature: 0.0
origin: {lat: 53.26805, lon: -0.52445, height: 0.0}
