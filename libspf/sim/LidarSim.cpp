#include "libspf/sim/LidarSim.h"

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/io/DatasetObservations.h"

namespace spf::sim
{
namespace
{
std::vector<Circle> circlesAtHeight(const World& w, double z)
{
	std::vector<Circle> out;
	for (std::size_t i = 0; i < w.cylinders.size(); ++i)
	{
		const auto& c = w.cylinders[i];
		if (c.z0 <= z && z <= c.z1) out.push_back({c.x, c.y, c.r, static_cast<int>(i)});
	}
	return out;
}
}  // namespace

mrpt::poses::CPose3D LidarParams::statedMount() const
{
	return mountKnown ? mrpt::poses::CPose3D(x, y, z, yawDeg * M_PI / 180.0, 0, 0) : mrpt::poses::CPose3D();
}

LidarSim::LidarSim(const World& world, const LidarParams& p) : m_p(p), m_caster(circlesAtHeight(world, p.z))
{
	if (p.beams < 2) throw Error("lidar: at least 2 beams");
	if (!(p.fovDeg > 0 && p.fovDeg <= 360)) throw Error("lidar: fov_deg must be in (0, 360]");
	if (!(p.minRange >= 0 && p.maxRange > p.minRange)) throw Error("lidar: need 0 <= min_range < max_range");
	if (p.rangeSigma < 0 || p.dropout < 0 || p.dropout > 1) throw Error("lidar: invalid noise or dropout");
	const double fov = p.fovDeg * M_PI / 180.0;
	// A full turn has N gaps (the last beam is one increment short of the first); a partial
	// field of view spans N-1 gaps edge to edge.
	m_increment = (p.fovDeg >= 360.0) ? fov / p.beams : fov / (p.beams - 1);
	const double first = -0.5 * (p.beams - 1) * m_increment;
	for (int i = 0; i < p.beams; ++i) m_angles.push_back(first + i * m_increment);
}

CircleHit LidarSim::trueHit(const TruthSample& pose, int i) const
{
	const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
	const double ox = pose.x + c * m_p.x - s * m_p.y, oy = pose.y + s * m_p.x + c * m_p.y;
	const double a = pose.yaw + m_p.yawDeg * M_PI / 180.0 + m_angles[i];
	return m_caster.cast(ox, oy, std::cos(a), std::sin(a), m_p.maxRange);
}

LidarScan LidarSim::scan(const TruthSample& pose, std::mt19937_64& rng) const
{
	LidarScan out;
	out.ranges.resize(m_angles.size());
	out.valid.resize(m_angles.size());
	std::normal_distribution<double> noise(0.0, 1.0);
	std::uniform_real_distribution<double> u01(0.0, 1.0);
	for (int i = 0; i < static_cast<int>(m_angles.size()); ++i)
	{
		const CircleHit h = trueHit(pose, i);
		// Draw both numbers for every beam so a change in one beam leaves the others' noise.
		const double n = noise(rng), drop = u01(rng);
		double r = h.range + m_p.rangeSigma * n;
		const bool ok = h.hit && drop >= m_p.dropout && r >= m_p.minRange && r <= m_p.maxRange;
		out.ranges[i] = ok ? static_cast<float>(r) : static_cast<float>(m_p.maxRange);
		out.valid[i] = ok ? 1 : 0;
	}
	return out;
}

LidarScanCsv LidarSim::toCsvScan(const LidarScan& scan) const
{
	LidarScanCsv csv;
	csv.angleMin = m_angles.front();
	csv.angleMax = m_angles.back();
	csv.angleIncrement = m_increment;
	csv.scanTime = 1.0 / 30;
	csv.rangeMin = m_p.minRange;
	csv.rangeMax = m_p.maxRange;
	csv.ranges.resize(scan.ranges.size());
	for (std::size_t i = 0; i < scan.ranges.size(); ++i)
		csv.ranges[i] = scan.valid[i] ? scan.ranges[i] : static_cast<float>(m_p.maxRange + 1.0);
	return csv;
}

mrpt::obs::CObservation2DRangeScan::Ptr LidarSim::toObservation(const LidarScan& scan, mrpt::Clock::time_point t) const
{
	return makeScanObservation(toCsvScan(scan), m_p.statedMount(), t, static_cast<float>(m_p.rangeSigma));
}

}  // namespace spf::sim
