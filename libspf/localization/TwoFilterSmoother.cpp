#include "libspf/localization/TwoFilterSmoother.h"

#include <mrpt/core/bits_math.h>

#include <Eigen/Dense>
#include <cmath>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
double wrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Eigen::Matrix3d floored(const mrpt::math::CMatrixDouble33& c, const TSmootherOptions& o)
{
	Eigen::Matrix3d m = c.asEigen();
	const double p2 = o.min_position_sigma * o.min_position_sigma;
	const double h2 = mrpt::DEG2RAD(o.min_heading_sigma_deg) * mrpt::DEG2RAD(o.min_heading_sigma_deg);
	m(0, 0) += p2;
	m(1, 1) += p2;
	m(2, 2) += h2;
	return m;
}
}  // namespace

std::vector<PoseGaussian> fuseTwoFilter(
	const std::vector<PoseGaussian>& forward, const std::vector<PoseGaussian>& backward, const TSmootherOptions& o)
{
	if (forward.size() != backward.size()) throw Error("smoother: forward and backward passes differ in length");
	std::vector<PoseGaussian> out(forward.size());
	for (std::size_t k = 0; k < forward.size(); ++k)
	{
		const auto& f = forward[k];
		const auto& b = backward[k];
		const Eigen::Matrix3d Pf = floored(f.cov, o), Pb = floored(b.cov, o);
		// The backward heading is the same robot's heading: no reversal to undo.
		const Eigen::Vector3d xf(f.pose.x, f.pose.y, f.pose.phi);
		Eigen::Vector3d xb(b.pose.x, b.pose.y, b.pose.phi);
		xb(2) = xf(2) + wrapPi(xb(2) - xf(2));	// heading difference taken the short way
		const Eigen::Vector3d d = xb - xf;
		const double m2 = d.dot((Pf + Pb).ldlt().solve(d));
		auto& s = out[k];
		s.t = f.t;
		if (m2 > o.gate_sigmas * o.gate_sigmas)
		{
			// Two modes: keep the more certain pass instead of a pose between them.
			const auto& keep = Pf.trace() <= Pb.trace() ? f : b;
			s.pose = keep.pose;
			s.cov = keep.cov;
			continue;
		}
		const Eigen::Matrix3d If = Pf.inverse(), Ib = Pb.inverse();
		const Eigen::Matrix3d P = (If + Ib).inverse();
		const Eigen::Vector3d x = P * (If * xf + Ib * xb);
		s.pose = {x(0), x(1), wrapPi(x(2))};
		s.cov = mrpt::math::CMatrixDouble33(P);
	}
	return out;
}
}  // namespace spf
