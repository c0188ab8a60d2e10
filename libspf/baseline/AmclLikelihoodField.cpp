#include "libspf/baseline/AmclLikelihoodField.h"

#include <algorithm>
#include <cmath>

#include "libspf/core/Error.h"

namespace spf
{
AmclLikelihoodField::AmclLikelihoodField(const mrpt::maps::COccupancyGridMap2D& grid, const LikelihoodFieldParams& p)
	: m_p(p)
{
	if (!(p.sigmaHit > 0) || !(p.maxDist > 0) || p.maxBeams < 2)
		throw Error("amcl: likelihood field needs sigma_hit > 0, laser_likelihood_max_dist > 0, max_beams >= 2");
	m_sx = static_cast<int>(grid.getSizeX());
	m_sy = static_cast<int>(grid.getSizeY());
	if (m_sx == 0 || m_sy == 0) throw Error("amcl: empty occupancy grid");
	m_x0 = grid.getXMin();
	m_y0 = grid.getYMin();
	m_res = grid.getResolution();
	m_hitDenom = 2.0 * p.sigmaHit * p.sigmaHit;
	const std::size_t n = static_cast<std::size_t>(m_sx) * static_cast<std::size_t>(m_sy);
	m_cells.resize(n);
	// MRPT stores the probability of a cell being free; map_server's trinary thresholds are
	// on the occupancy probability (occupied_thresh 0.65, free_thresh 0.196).
	for (int cy = 0; cy < m_sy; ++cy)
		for (int cx = 0; cx < m_sx; ++cx)
		{
			const double occ = 1.0 - grid.getCell(cx, cy);
			const std::size_t i = static_cast<std::size_t>(cx + cy * m_sx);
			m_cells[i] = occ > 0.65 ? Cell::Occupied : occ < 0.196 ? Cell::Free : Cell::Unknown;
			if (m_cells[i] == Cell::Free) m_free.push_back(i);
		}
	// Exact Euclidean distance to the nearest occupied cell centre, capped: stamp a disc of
	// radius maxDist around every occupied cell.
	m_dist.assign(n, static_cast<float>(p.maxDist));
	const int r = static_cast<int>(std::ceil(p.maxDist / m_res));
	std::vector<float> kernel(static_cast<std::size_t>((2 * r + 1) * (2 * r + 1)));
	for (int dy = -r; dy <= r; ++dy)
		for (int dx = -r; dx <= r; ++dx)
			kernel[static_cast<std::size_t>((dy + r) * (2 * r + 1) + dx + r)] =
				static_cast<float>(std::min(p.maxDist, m_res * std::hypot(dx, dy)));
	for (int cy = 0; cy < m_sy; ++cy)
		for (int cx = 0; cx < m_sx; ++cx)
		{
			if (m_cells[static_cast<std::size_t>(cx + cy * m_sx)] != Cell::Occupied) continue;
			for (int y = std::max(0, cy - r); y <= std::min(m_sy - 1, cy + r); ++y)
			{
				// The kernel row, indexed by x - cx + r: an origin shifted by -cx would point outside it.
				const float* k = &kernel[static_cast<std::size_t>((y - cy + r) * (2 * r + 1))];
				float* d = &m_dist[static_cast<std::size_t>(y * m_sx)];
				for (int x = std::max(0, cx - r); x <= std::min(m_sx - 1, cx + r); ++x)
					d[x] = std::min(d[x], k[x - cx + r]);
			}
		}
}

double AmclLikelihoodField::distance(double x, double y) const
{
	const int cx = static_cast<int>(std::floor((x - m_x0) / m_res));
	const int cy = static_cast<int>(std::floor((y - m_y0) / m_res));
	if (cx < 0 || cy < 0 || cx >= m_sx || cy >= m_sy) return m_p.maxDist;
	return m_dist[static_cast<std::size_t>(cx + cy * m_sx)];
}

void AmclLikelihoodField::selectBeams(const mrpt::obs::CObservation2DRangeScan& scan, LikelihoodFieldBeams& out) const
{
	out.range.clear();
	out.cosA.clear();
	out.sinA.clear();
	const std::size_t n = scan.getScanSize();
	out.rangeMax = m_p.laserMaxRange > 0 ? m_p.laserMaxRange : scan.maxRange;
	const double rangeMin = m_p.laserMinRange > 0 ? m_p.laserMinRange : 0.0;
	const auto sp = scan.sensorPose;
	out.sensorPose = mrpt::math::TPose2D(sp.x(), sp.y(), sp.yaw());
	if (n == 0) return;
	const std::size_t step = std::max<std::size_t>(1, (n - 1) / (m_p.maxBeams - 1));
	for (std::size_t i = 0; i < n; i += step)
	{
		double range = scan.getScanRange(i);
		if (!scan.getScanRangeValidity(i) || !std::isfinite(range)) continue;  // no return
		if (range <= rangeMin) range = out.rangeMax;  // nav2: too close counts as max range
		if (range >= out.rangeMax) continue;
		const double a = scan.getScanAngle(i);
		out.range.push_back(range);
		out.cosA.push_back(std::cos(a));
		out.sinA.push_back(std::sin(a));
	}
}

double AmclLikelihoodField::scanLikelihood(const LikelihoodFieldBeams& b, const mrpt::math::TPose2D& pose) const
{
	const double c = std::cos(pose.phi), s = std::sin(pose.phi);
	const double lx = pose.x + c * b.sensorPose.x - s * b.sensorPose.y;
	const double ly = pose.y + s * b.sensorPose.x + c * b.sensorPose.y;
	const double la = pose.phi + b.sensorPose.phi;
	const double cl = std::cos(la), sl = std::sin(la);
	const double zRandTerm = m_p.zRand / b.rangeMax;
	double p = 1.0;
	for (std::size_t i = 0; i < b.range.size(); ++i)
	{
		const double r = b.range[i];
		// beam direction in the map: rotate (cosA, sinA) by the laser's heading
		const double hx = lx + r * (cl * b.cosA[i] - sl * b.sinA[i]);
		const double hy = ly + r * (sl * b.cosA[i] + cl * b.sinA[i]);
		const double z = distance(hx, hy);
		const double pz = m_p.zHit * std::exp(-(z * z) / m_hitDenom) + zRandTerm;
		p += pz * pz * pz;
	}
	return p;
}
}  // namespace spf
