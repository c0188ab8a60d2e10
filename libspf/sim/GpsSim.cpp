#include "libspf/sim/GpsSim.h"

#include <cmath>

#include "libspf/core/Error.h"

namespace spf::sim
{
GpsSim::GpsSim(const GpsParams& p, std::uint64_t seed, const Site& site)
	: m_p(p), m_noise(parseGpsNoiseSpec(p.model)), m_model(m_noise, seed), m_site(site)
{
	if (p.every < 1) throw Error("gps: 'every' must be at least 1");
	for (const auto& w : p.outages)
		if (w.duration < 0) throw Error("gps: outage durations must be non-negative");
	for (const auto& w : p.offsets)
		if (w.duration < 0) throw Error("gps: offset durations must be non-negative");
}

void GpsSim::antenna(const TruthSample& s, double& east, double& north) const
{
	const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
	east = s.x + c * m_p.x - sn * m_p.y;
	north = s.y + sn * m_p.x + c * m_p.y;
}

std::optional<SimulatedFix> GpsSim::step(int index, const TruthSample& pose, mrpt::Clock::time_point stamp)
{
	if (!m_p.enabled || index % m_p.every != 0) return std::nullopt;
	for (const auto& w : m_p.outages)
		if (pose.t >= w.start && pose.t < w.start + w.duration) return std::nullopt;
	SimulatedFix out;
	antenna(pose, out.trueEast, out.trueNorth);
	const GpsNoiseSample n = m_model.sample(pose.t);
	out.east = out.trueEast + n.east;
	out.north = out.trueNorth + n.north;
	for (const auto& w : m_p.offsets)
		if (pose.t >= w.start && pose.t < w.start + w.duration)
		{
			const RowFrame& f = m_site.frame;
			out.east += w.along * f.ux + w.across * f.nx;
			out.north += w.along * f.uy + w.across * f.ny;
		}
	out.outlier = n.outlier;
	out.fix.timestamp = stamp;
	out.fix.position = m_site.origin.toGeodetic({out.east, out.north, m_p.z});
	out.fix.sigma_m = n.statedSigma;
	out.fix.fixQuality = m_p.fixQuality;
	return out;
}
}  // namespace spf::sim
