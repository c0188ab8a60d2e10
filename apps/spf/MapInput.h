#pragma once
// Command-line inputs shared by the commands that need a map or a georeference: `--map`
// (a vineyard survey, any format the map builder reads) and `--origin lat,lon[,height]`.

#include <optional>
#include <string>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf::cli
{
/** The map geometry of a saved CSemanticWallMap, or, for survey files (.geojson, .json, .gpkg,
 * .shp, .csv, .kml), built with the given survey configuration YAML (empty: the built-in
 * defaults, which read the Riseholme schema). */
MapGeometry loadMapInput(const std::string& path, const std::string& surveyConfig = "");

/** The one parser of `--origin`: "lat,lon" or "lat,lon,height" (WGS84 degrees, metres).
 * Throws spf::Error naming the bad item, or GeoOrigin's error for an out-of-range value. */
GeoOrigin parseOrigin(const std::string& text);

/** The georeference from --origin, else from --map, else nullopt. */
std::optional<GeoOrigin> originFrom(const std::string& originText, const std::string& mapPath,
	const std::string& surveyConfig = "");
}  // namespace spf::cli
