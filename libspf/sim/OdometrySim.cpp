#include "libspf/sim/OdometrySim.h"

#include <mrpt/math/wrap2pi.h>

#include <cmath>

namespace spf::sim
{
mrpt::poses::CPose2D OdometrySim::step(const TruthSample& s, std::mt19937_64& rng)
{
	std::normal_distribution<double> n01(0.0, 1.0);
	// Always draw the same numbers per step so streams do not shift between configurations.
	const double nLong = n01(rng), nLat = n01(rng), nHead = n01(rng);
	// (A fourth number only when turn noise is on: scenarios without it keep their streams.)
	const double nTurn = m_p.turnNoiseDegPerSqrtRad > 0 ? n01(rng) : 0.0;
	if (!m_started)
	{
		m_started = true;
		m_prev = s;
		return m_odom;
	}
	if (!s.teleported)
	{
		const mrpt::poses::CPose2D a(m_prev.x, m_prev.y, m_prev.yaw), b(s.x, s.y, s.yaw);
		const mrpt::poses::CPose2D inc = b - a;	 // in the previous robot frame
		const double dist = std::hypot(inc.x(), inc.y());
		const double deg = M_PI / 180.0;
		const double scale = 1.0 + m_p.scaleError + m_p.slipSigma * nLong;
		const double dx = inc.x() * scale;
		const double dy = inc.y() * scale + dist * m_p.lateralSlipSigma * nLat;
		const double dphi = inc.phi() * (1.0 + m_p.headingScaleError) + dist * m_p.headingDriftDegPerM * deg +
			std::sqrt(dist) * m_p.headingNoiseDegPerSqrtM * deg * nHead +
			std::sqrt(std::abs(inc.phi())) * m_p.turnNoiseDegPerSqrtRad * deg * nTurn;
		m_odom = m_odom + mrpt::poses::CPose2D(dx, dy, mrpt::math::wrapToPi(dphi));
	}
	m_prev = s;
	return m_odom;
}
}  // namespace spf::sim
