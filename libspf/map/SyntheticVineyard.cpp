#include "libspf/map/SyntheticVineyard.h"

#include "libspf/core/Error.h"
#include "libspf/map/SurveyMapBuilder.h"

namespace spf
{
SyntheticVineyardSpec riseholmeLikeSpec() { return SyntheticVineyardSpec{}; }

MapGeometry makeSyntheticVineyard(const SyntheticVineyardSpec& spec)
{
	if (spec.rows < 1 || spec.bays < 1 || spec.trunksPerBay < 0 || !(spec.rowLength > 0) ||
		!(spec.rowSpacing > 0))
		throw Error("synthetic vineyard: rows, bays, row length and spacing must be positive");
	MapGeometry g;
	g.origin = spec.origin;
	const int perBay = spec.trunksPerBay + 1;  // intervals per bay
	const int intervals = spec.bays * perBay;
	const double step = spec.rowLength / intervals;
	for (int r = 0; r < spec.rows; ++r)
	{
		g.rowNames.push_back("row_" + std::to_string(r + 1));
		const double y = r * spec.rowSpacing;
		for (int i = 0; i <= intervals; ++i)
		{
			Landmark lm;
			lm.x = i * step;
			lm.y = y;
			lm.cls = (i % perBay == 0) ? LandmarkClass::Pole : LandmarkClass::Trunk;
			lm.row = r;
			lm.id = g.rowNames.back() + (lm.cls == LandmarkClass::Pole ? "_post_" : "_vine_") +
					std::to_string(i);
			g.landmarks.push_back(std::move(lm));
		}
	}
	g.walls = wallsFromOrderedLandmarks(g.landmarks);
	return g;
}
}  // namespace spf
