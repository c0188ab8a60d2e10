#include "libspf/baseline/AmclMotionModel.h"

#include <algorithm>
#include <cmath>

namespace spf
{
namespace
{
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

DiffMotionIncrement decomposeDiffMotion(const mrpt::math::TPose2D& d, const DiffMotionAlphas& a)
{
	DiffMotionIncrement m;
	m.trans = std::hypot(d.x, d.y);
	// nav2_amcl: "Avoid computing a bearing from two poses that are extremely near each other
	// (happens on in-place rotation)."
	m.rot1 = m.trans < 0.01 ? 0.0 : std::atan2(d.y, d.x);
	m.rot2 = wrap(d.phi - m.rot1);
	// "We want to treat backward and forward motion symmetrically for the noise model to be
	// applied below."
	const double r1 = std::min(std::abs(m.rot1), std::abs(wrap(m.rot1 - M_PI)));
	const double r2 = std::min(std::abs(m.rot2), std::abs(wrap(m.rot2 - M_PI)));
	const double t2 = m.trans * m.trans;
	m.sigmaRot1 = std::sqrt(a.alpha1 * r1 * r1 + a.alpha2 * t2);
	m.sigmaTrans = std::sqrt(a.alpha3 * t2 + a.alpha4 * r1 * r1 + a.alpha4 * r2 * r2);
	m.sigmaRot2 = std::sqrt(a.alpha1 * r2 * r2 + a.alpha2 * t2);
	return m;
}

void sampleDiffMotion(mrpt::math::TPose2D& p, const DiffMotionIncrement& m, std::mt19937_64& rng)
{
	std::normal_distribution<double> n01(0.0, 1.0);
	const double rot1 = wrap(m.rot1 - m.sigmaRot1 * n01(rng));
	const double trans = m.trans - m.sigmaTrans * n01(rng);
	const double rot2 = wrap(m.rot2 - m.sigmaRot2 * n01(rng));
	p.x += trans * std::cos(p.phi + rot1);
	p.y += trans * std::sin(p.phi + rot1);
	p.phi = wrap(p.phi + rot1 + rot2);
}
}  // namespace spf
