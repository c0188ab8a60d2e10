#pragma once
// Export of a semantic map as GeoJSON in WGS84 lon/lat, so that it can be laid over the
// survey in any GIS: one LineString per wall (properties kind="wall", class, row,
// row_index, wall_index, length_m), and optionally one Point per landmark (kind="landmark",
// class, row, row_index, id); fields a feature kind does not use are null.

#include <string>

#include "libspf/geometry/MapGeometry.h"

namespace spf
{
struct MapExportOptions
{
	bool landmarks = false;	 //!< also write the landmarks as Points
};

void exportMapGeoJson(const MapGeometry& g, const std::string& path, const MapExportOptions& options = {});

}  // namespace spf
