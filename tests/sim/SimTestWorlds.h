#pragma once
// Small hand-made sites for the simulator's geometry tests.

#include "libspf/sim/Site.h"

namespace spf::sim::test
{
/** A site with landmarks at the given local positions (one row along +y at x = 0). */
inline Site siteWithLandmarks(const std::vector<std::pair<double, double>>& xy, LandmarkClass cls = LandmarkClass::Trunk)
{
	Site site;
	site.origin = GeoOrigin(53.268, -0.5245, 0);
	RowLine row;
	row.name = "row_1";
	row.l = 0;
	row.sBegin = -10;
	row.sEnd = 10;
	site.rows.push_back(row);
	int n = 0;
	for (const auto& [x, y] : xy)
	{
		PlantedLandmark lm;
		lm.x = x;
		lm.y = y;
		lm.cls = cls;
		lm.row = 0;
		lm.numberInRow = ++n;
		lm.name = "T" + std::to_string(n);
		site.landmarks.push_back(lm);
	}
	return site;
}
}  // namespace spf::sim::test
