#include "libspf/frontend/MapLandmarkClassifier.h"

#include <cmath>

#include "libspf/core/Error.h"

namespace spf::frontend
{
MapLandmarkClassifier::MapLandmarkClassifier(const std::vector<Landmark>& lms, MapClassifierOptions opts)
	: m_lms(lms), m_opts(opts), m_cell(opts.gate)
{
	if (!(opts.gate > 0)) throw Error("map landmark classifier: gate must be > 0");
	for (std::size_t i = 0; i < m_lms.size(); ++i)
	{
		if (!std::isfinite(m_lms[i].x) || !std::isfinite(m_lms[i].y))
			throw Error("map landmark classifier: landmark '" + m_lms[i].id + "' has a non-finite position");
		m_grid[key(long(std::floor(m_lms[i].x / m_cell)), long(std::floor(m_lms[i].y / m_cell)))].push_back(i);
	}
}

const Landmark* MapLandmarkClassifier::nearest(double x, double y) const
{
	const long cx = long(std::floor(x / m_cell)), cy = long(std::floor(y / m_cell));
	const Landmark* best = nullptr;
	double bestD = m_opts.gate;
	for (long dx = -1; dx <= 1; ++dx)
		for (long dy = -1; dy <= 1; ++dy)
		{
			const auto it = m_grid.find(key(cx + dx, cy + dy));
			if (it == m_grid.end()) continue;
			for (auto i : it->second)
			{
				const double d = std::hypot(m_lms[i].x - x, m_lms[i].y - y);
				if (d <= bestD) bestD = d, best = &m_lms[i];
			}
		}
	return best;
}

int MapLandmarkClassifier::classify(std::vector<BevLandmark>& dets, const mrpt::poses::CPose2D& pose) const
{
	int n = 0;
	std::vector<BevLandmark> kept;
	kept.reserve(dets.size());
	for (auto& d : dets)
	{
		double gx, gy;
		pose.composePoint(d.x, d.y, gx, gy);
		const Landmark* m = nearest(gx, gy);
		if (m && (!d.cls || m_opts.overrideDetectorClass))
		{
			d.cls = m->cls;
			++n;
		}
		if (m || !m_opts.dropUnmatched) kept.push_back(d);
	}
	dets.swap(kept);
	return n;
}
}  // namespace spf::frontend
