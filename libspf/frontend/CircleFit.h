#pragma once
// Circle fitting for the few LiDAR points a trunk or a post returns: a circle of known
// radius behind the points (a few returns of a 3-12 cm object with ~1 cm range noise do not
// constrain a free radius; on the Riseholme scans a free fit was trusted for ~3 % of the
// detections and changed no result).

#include <vector>

namespace spf::frontend
{
struct Point2
{
	double x = 0, y = 0;
};

struct CircleFitResult
{
	bool ok = false;
	double cx = 0, cy = 0, r = 0;
	double rmsResidual = 0;	 //!< RMS of |p - c| - r over the points [m]
	int iterations = 0;
};

/** Best centre for a circle of known radius `r` seen from the origin (the sensor): the
 * centre lies behind the points, away from the sensor. Works from one point upwards. */
CircleFitResult fitCircleFixedRadius(const std::vector<Point2>& pts, double r, int maxIterations = 8);

}  // namespace spf::frontend
