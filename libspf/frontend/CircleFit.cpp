#include "libspf/frontend/CircleFit.h"

#include <Eigen/Dense>
#include <cmath>

namespace spf::frontend
{
namespace
{
double rmsResidual(const std::vector<Point2>& pts, double cx, double cy, double r)
{
	double s = 0;
	for (const auto& p : pts)
	{
		const double d = std::hypot(p.x - cx, p.y - cy) - r;
		s += d * d;
	}
	return pts.empty() ? 0 : std::sqrt(s / pts.size());
}
}  // namespace

CircleFitResult fitCircleFixedRadius(const std::vector<Point2>& pts, double r, int maxIterations)
{
	CircleFitResult res;
	if (pts.empty() || !(r > 0)) return res;
	// Start on the sensor ray through the points' mean, one radius behind them.
	double mx = 0, my = 0;
	for (const auto& p : pts) mx += p.x, my += p.y;
	mx /= pts.size();
	my /= pts.size();
	const double n = std::hypot(mx, my);
	if (n < 1e-9) return res;
	Eigen::Vector2d c(mx + r * mx / n, my + r * my / n);
	if (pts.size() >= 2)
	{
		for (int it = 0; it < maxIterations; ++it)
		{
			Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
			Eigen::Vector2d g = Eigen::Vector2d::Zero();
			for (const auto& p : pts)
			{
				const double dx = p.x - c(0), dy = p.y - c(1);
				const double d = std::hypot(dx, dy);
				if (d < 1e-12) continue;
				const Eigen::Vector2d J(-dx / d, -dy / d);
				H += J * J.transpose();
				g += J * (d - r);
			}
			// Points on a short arc constrain the centre poorly along the viewing ray:
			// a small prior towards the initial guess keeps the step bounded.
			H += 1e-6 * Eigen::Matrix2d::Identity();
			const Eigen::Vector2d step = H.ldlt().solve(-g);
			if (!step.allFinite()) break;
			c += step;
			res.iterations = it + 1;
			if (step.norm() < 1e-7) break;
		}
		// The centre must stay behind the points as seen from the sensor.
		if (std::hypot(c(0), c(1)) < n)
			c = Eigen::Vector2d(mx + r * mx / n, my + r * my / n);
	}
	res.ok = true;
	res.cx = c(0);
	res.cy = c(1);
	res.r = r;
	res.rmsResidual = rmsResidual(pts, res.cx, res.cy, r);
	return res;
}
}  // namespace spf::frontend
