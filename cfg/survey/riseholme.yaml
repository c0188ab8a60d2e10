# Survey -> semantic wall map configuration for the Riseholme schema
# (maps/riseholme/riseholme_poles_trunk.geojson). These values are also the built-in
# defaults, except row_ends (default 0: the survey as it is). Every key is described in docs/survey.md.

layer: ""                      # "" = the file's only non-empty layer
id_attribute: feature_name     # names features in messages and exports
assumed_crs: ""                # CRS of files that declare none; "" = WGS84 lon/lat (RFC 7946)

csv:                           # CSV sources: candidate column names (case-insensitive)
  x_columns: [lon, longitude, x, lng, easting]
  y_columns: [lat, latitude, y, northing]
  geometry_columns: [wkt, geometry, geom, the_geom]

classes:                       # point features: class from an attribute
  attribute: feature_type
  values:
    vine: trunk
    row_post: pole
  unknown: error               # a value not listed: error | warn (= skip the feature)

rows:                          # point features: row id, per survey class value
  vine:     { attribute: vine_vine_row_id }
  row_post: { attribute: row_post_id, pattern: '^(row_\d+)_post_\d+$' }

row_lines:                     # (Multi)LineString features: one row each, posts at the vertices
  row: { attribute: row_id }
  trunk_spacing: 1.4           # m between trunks, centred within each post-to-post span
  post_clearance: 0.6          # m, no trunk closer than this to a post

row_ends:                      # what the survey leaves out at the ends of the rows
  assembly_length: 0.8         # m: end (anchor) assembly seen by the LiDAR beyond each row's
                               # outermost post (rh_run1 scans at RTK poses: returns up to 0.8 m
                               # beyond the surveyed end posts, docs/survey.md); default 0

validation:
  duplicate: { distance: 0.10, policy: error }   # landmarks closer than this
  off_row:   { distance: 0.50, policy: error }   # landmark distance from its row's line
  short_row: { min_landmarks: 2, policy: error }

origin: centroid               # or { lat: 53.268, lon: -0.5245, height: 0 }
