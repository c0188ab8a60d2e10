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

CircleFitResult fitCircleKasa(const std::vector<Point2>& pts)
{
	CircleFitResult res;
	if (pts.size() < 3) return res;
	// Centre the data first: the normal equations are badly conditioned for small circles
	// far from the origin otherwise.
	double mx = 0, my = 0;
	for (const auto& p : pts) mx += p.x, my += p.y;
	mx /= pts.size();
	my /= pts.size();
	Eigen::MatrixXd A(pts.size(), 3);
	Eigen::VectorXd b(pts.size());
	for (std::size_t i = 0; i < pts.size(); ++i)
	{
		const double x = pts[i].x - mx, y = pts[i].y - my;
		A(i, 0) = x;
		A(i, 1) = y;
		A(i, 2) = 1;
		b(i) = -(x * x + y * y);
	}
	Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
	if (qr.rank() < 3) return res;	// collinear points: no circle
	const Eigen::Vector3d s = qr.solve(b);
	const double cx = -s(0) / 2, cy = -s(1) / 2;
	const double r2 = cx * cx + cy * cy - s(2);
	if (!(r2 > 0) || !std::isfinite(r2)) return res;
	res.ok = true;
	res.cx = cx + mx;
	res.cy = cy + my;
	res.r = std::sqrt(r2);
	res.rmsResidual = rmsResidual(pts, res.cx, res.cy, res.r);
	return res;
}

CircleFitResult refineCircleGeometric(const std::vector<Point2>& pts, const CircleFitResult& init,
	int maxIterations)
{
	if (!init.ok || pts.size() < 3) return init;
	Eigen::Vector3d q(init.cx, init.cy, init.r);
	double cost = rmsResidual(pts, q(0), q(1), q(2));
	double lambda = 1e-3;
	CircleFitResult res = init;
	for (int it = 0; it < maxIterations; ++it)
	{
		Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
		Eigen::Vector3d g = Eigen::Vector3d::Zero();
		for (const auto& p : pts)
		{
			const double dx = p.x - q(0), dy = p.y - q(1);
			const double d = std::hypot(dx, dy);
			if (d < 1e-12) continue;
			const Eigen::Vector3d J(-dx / d, -dy / d, -1.0);  // d(residual)/d(cx,cy,r)
			const double e = d - q(2);
			H += J * J.transpose();
			g += J * e;
		}
		Eigen::Matrix3d Hd = H;
		Hd.diagonal() *= (1 + lambda);
		const Eigen::Vector3d step = Hd.ldlt().solve(-g);
		if (!step.allFinite()) break;
		const Eigen::Vector3d qn = q + step;
		const double cn = rmsResidual(pts, qn(0), qn(1), qn(2));
		res.iterations = it + 1;
		if (cn < cost && qn(2) > 0)
		{
			q = qn;
			cost = cn;
			lambda *= 0.3;
			if (step.norm() < 1e-7) break;
		}
		else
			lambda *= 10;
	}
	res.cx = q(0);
	res.cy = q(1);
	res.r = q(2);
	res.rmsResidual = cost;
	return res;
}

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
