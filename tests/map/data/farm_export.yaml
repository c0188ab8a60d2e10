# The survey configuration of farm_export.geojson: a farm-management GIS export whose rows
# are LineStrings named in `id`, among blocks, a building, points of interest and a drain.
where: "type = 'row'"
id_attribute: id
row_lines:
  row: { attribute: id }
