#pragma once
// Circle fitting for the few LiDAR points a trunk or a post returns: an algebraic fit
// (Kasa, closed form) refined by Gauss-Newton on the geometric distances, and a
// fixed-radius fit for clusters too small to constrain the radius.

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

/** Kasa algebraic fit (linear least squares on x^2+y^2+Dx+Ey+F=0). Needs >= 3 non-collinear points. */
CircleFitResult fitCircleKasa(const std::vector<Point2>& pts);

/** Geometric least squares (Gauss-Newton/Levenberg damping) from an initial circle. */
CircleFitResult refineCircleGeometric(const std::vector<Point2>& pts, const CircleFitResult& init,
	int maxIterations = 10);

/** Best centre for a circle of known radius `r` seen from the origin (the sensor): the
 * centre lies behind the points, away from the sensor. Works from one point upwards. */
CircleFitResult fitCircleFixedRadius(const std::vector<Point2>& pts, double r, int maxIterations = 8);

}  // namespace spf::frontend
