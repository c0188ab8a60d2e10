#include "libspf/map/SyntheticVineyard.h"

#include "libspf/core/Error.h"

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
		const std::size_t first = g.landmarks.size();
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
		for (std::size_t i = first + 1; i < g.landmarks.size(); ++i)
		{
			const Landmark& a = g.landmarks[i - 1];
			const Landmark& b = g.landmarks[i];
			const bool pole = a.cls == LandmarkClass::Pole || b.cls == LandmarkClass::Pole;
			g.walls.push_back(
				{a.x, a.y, b.x, b.y, pole ? LandmarkClass::Pole : LandmarkClass::Trunk, r});
		}
	}
	return g;
}
}  // namespace spf
