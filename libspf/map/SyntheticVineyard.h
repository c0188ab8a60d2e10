#pragma once
// Regular synthetic vineyards (straight parallel rows, posts at the bay ends, evenly spaced
// trunks between them) for benchmarks, tests and simulations without a survey.

#include "libspf/geometry/MapGeometry.h"

namespace spf
{
struct SyntheticVineyardSpec
{
	int rows = 10;
	double rowLength = 17.0;  //!< [m] first post to last post
	double rowSpacing = 2.5;  //!< [m] between row centre lines
	int bays = 3;  //!< post-to-post sections per row (posts per row = bays + 1)
	int trunksPerBay = 4;  //!< trunks between two consecutive posts
	/** Rows run along +x starting at x = 0; row k lies at y = k * rowSpacing. */
	GeoOrigin origin{53.268, -0.5245, 0.0};
};

/** The Riseholme layout: 10 rows of 17 m, 2.5 m apart, P-tttt-P-tttt-P-tttt-P. */
SyntheticVineyardSpec riseholmeLikeSpec();

/** Landmarks of every row (evenly spaced along the row) and the walls between consecutive
 * landmarks (pole if either end is a pole, else trunk). */
MapGeometry makeSyntheticVineyard(const SyntheticVineyardSpec& spec);
}  // namespace spf
