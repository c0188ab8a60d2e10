# A small block for tests: 3 rows of 8 m, slightly bowed.
rows: 3
row_length: 8.0
row_spacing: 2.5
vine_spacing: 1.0
post_every: 3
row_bearing_deg: 30
curvature: 0.003
origin: {lat: 53.26805, lon: -0.52445, height: 0.0}
