#pragma once
// The rows of a vineyard seen in one 2D scan: a family of parallel, equally spaced lines.
//
// A trunk or a post stands on a row line; weeds in the corridors, a hedge beyond the last row
// or a person behind the robot do not. Fitted to every return of the scan (canopy, trunks,
// weeds along the rows), the family holds far more evidence than the few returns of one
// landmark: its direction and phase come from all rows in view at once, the spacing from the
// map (the survey's rows).

#include <vector>

#include "libspf/frontend/CircleFit.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf::frontend
{
struct RowFamily
{
	double nx = 0, ny = 1;	//!< unit normal of the rows
	double phase = 0;  //!< a row line satisfies n.p = phase + k * spacing [m]
	double spacing = 0;	 //!< between neighbouring row lines [m]
	int support = 0;  //!< points within the tolerance of a row line
	int rivalSupport = 0;  //!< the best support of a direction more than 10 degrees away

	/** Distance of p across from the nearest row line [m]. */
	double offset(double x, double y) const;
};

/** The family of lines `spacing` apart holding the most of `pts` within +-`tolerance`
 * (directions in 1 degree steps, phases in 2 cm bins; counts with prefix sums, so linear in
 * the points per direction). No points: support 0. */
RowFamily fitRowFamily(const std::vector<Point2>& pts, double spacing, double tolerance);

/** The median distance between neighbouring rows of a map (each row's landmarks projected on
 * the mean row normal); 0 with fewer than two rows. */
double mapRowSpacing(const MapGeometry& map);
}  // namespace spf::frontend
