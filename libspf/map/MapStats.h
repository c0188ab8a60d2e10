#pragma once
// Summary figures of a semantic map (what `spf map info` prints): rows, landmarks and walls
// by class, wall length by class, extent and origin.

#include <array>
#include <string>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf
{
struct MapStats
{
	struct Row
	{
		std::string name;
		std::size_t landmarks = 0, walls = 0;
		double wallLength = 0;	//!< [m]
	};
	std::vector<Row> rows;
	std::array<std::size_t, kNumClasses> landmarks{};  //!< by classIndex()
	std::array<std::size_t, kNumClasses> walls{};
	std::array<double, kNumClasses> wallLength{};  //!< [m]
	double totalWallLength = 0;	 //!< [m]
	/** Bounding box of the landmarks: local [m] and WGS84 [deg]. Zero for an empty map. */
	double minX = 0, maxX = 0, minY = 0, maxY = 0;
	double minLat = 0, maxLat = 0, minLon = 0, maxLon = 0;
	GeoOrigin origin;
};

MapStats computeMapStats(const MapGeometry& g);

/** Human-readable, several lines. */
std::string formatMapStats(const MapStats& s);
/** One JSON object (keys documented in docs/survey.md). */
std::string formatMapStatsJson(const MapStats& s);

}  // namespace spf
