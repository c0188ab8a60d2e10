#pragma once
// The content of a semantic map, independent of MRPT: what the survey builder produces and
// what CSemanticWallMap stores, serializes and indexes.

#include <string>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/geo/GeoOrigin.h"

namespace spf
{
struct MapGeometry
{
	GeoOrigin origin;  //!< the local ENU frame of every coordinate below
	std::vector<std::string> rowNames;	//!< rowNames[Landmark::row], as named in the survey
	std::vector<Landmark> landmarks;  //!< grouped by row, each row ordered along the row
	std::vector<Wall> walls;  //!< consecutive landmarks of each row joined
};
}  // namespace spf
