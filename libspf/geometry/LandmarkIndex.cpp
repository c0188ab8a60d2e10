#include "libspf/geometry/LandmarkIndex.h"

#include <algorithm>
#include <cmath>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
// The grid has at most this many cells (64 MB of cell starts). Landmarks spread wider (a
// corrupt map before its checks refuse it, e.g. one at x = 1e300) get larger cells: queries
// stay exact, no cell index overflows.
constexpr double kMaxCells = 1 << 24;
}  // namespace

LandmarkIndex::LandmarkIndex(const std::vector<Landmark>& landmarks, double cellSize) : m_cell(cellSize)
{
	if (!(cellSize > 0)) throw Error("LandmarkIndex: cell size must be > 0");
	if (landmarks.empty()) return;
	double x1 = landmarks[0].x, y1 = landmarks[0].y;
	m_x0 = x1;
	m_y0 = y1;
	for (const auto& l : landmarks)
	{
		if (!std::isfinite(l.x) || !std::isfinite(l.y)) throw Error("LandmarkIndex: landmark '" + l.id + "' is not finite");
		m_x0 = std::min(m_x0, l.x);
		m_y0 = std::min(m_y0, l.y);
		x1 = std::max(x1, l.x);
		y1 = std::max(y1, l.y);
	}
	const double spanX = x1 - m_x0, spanY = y1 - m_y0;
	if (!std::isfinite(spanX) || !std::isfinite(spanY))
		throw Error("LandmarkIndex: the landmarks' extent is not finite (coordinates near the largest double)");
	auto cells = [&] { return (std::floor(spanX / m_cell) + 1) * (std::floor(spanY / m_cell) + 1); };
	while (cells() > kMaxCells) m_cell *= 2;
	m_nx = static_cast<long>(std::floor(spanX / m_cell)) + 1;
	m_ny = static_cast<long>(std::floor(spanY / m_cell)) + 1;
	std::vector<std::uint32_t> count(static_cast<std::size_t>(m_nx * m_ny) + 1, 0);
	auto cellOf = [&](double x, double y) {
		const auto ix = static_cast<long>(std::clamp(std::floor((x - m_x0) / m_cell), 0.0, double(m_nx - 1)));
		const auto iy = static_cast<long>(std::clamp(std::floor((y - m_y0) / m_cell), 0.0, double(m_ny - 1)));
		return static_cast<std::size_t>(iy * m_nx + ix);
	};
	for (const auto& l : landmarks) ++count[cellOf(l.x, l.y) + 1];
	for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
	m_cellStart = count;
	// The points themselves in cell order: a query reads each cell's points contiguously.
	m_x.resize(landmarks.size());
	m_y.resize(landmarks.size());
	m_cls.resize(landmarks.size());
	std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
	for (const auto& l : landmarks)
	{
		const std::uint32_t at = fill[cellOf(l.x, l.y)]++;
		m_x[at] = l.x;
		m_y[at] = l.y;
		m_cls[at] = l.cls;
	}
}

double LandmarkIndex::nearestSquaredDistance(
	double x, double y, double radius, std::optional<LandmarkClass> cls) const
{
	double best = radius * radius;
	if (m_x.empty() || !std::isfinite(x) || !std::isfinite(y) || std::isnan(radius)) return best;
	// The cells the query disc touches, clipped to the grid in floating point (a query far
	// outside the grid would overflow a cell index).
	const double fx0 = std::floor((x - radius - m_x0) / m_cell), fx1 = std::floor((x + radius - m_x0) / m_cell);
	const double fy0 = std::floor((y - radius - m_y0) / m_cell), fy1 = std::floor((y + radius - m_y0) / m_cell);
	if (fx1 < 0 || fy1 < 0 || fx0 > double(m_nx - 1) || fy0 > double(m_ny - 1)) return best;
	const auto ix0 = static_cast<long>(std::max(fx0, 0.0)), ix1 = static_cast<long>(std::min(fx1, double(m_nx - 1)));
	const auto iy0 = static_cast<long>(std::max(fy0, 0.0)), iy1 = static_cast<long>(std::min(fy1, double(m_ny - 1)));
	for (long iy = iy0; iy <= iy1; ++iy)
		for (long ix = ix0; ix <= ix1; ++ix)
		{
			const std::size_t c = static_cast<std::size_t>(iy * m_nx + ix);
			for (std::uint32_t k = m_cellStart[c]; k < m_cellStart[c + 1]; ++k)
			{
				if (cls && m_cls[k] != *cls) continue;
				const double dx = m_x[k] - x, dy = m_y[k] - y;
				best = std::min(best, dx * dx + dy * dy);
			}
		}
	return best;
}

double LandmarkIndex::nearestSquaredDistanceBruteForce(const std::vector<Landmark>& landmarks, double x, double y,
	double radius, std::optional<LandmarkClass> cls)
{
	double best = radius * radius;
	for (const auto& l : landmarks)
		if (!cls || l.cls == *cls) best = std::min(best, (l.x - x) * (l.x - x) + (l.y - y) * (l.y - y));
	return best;
}
}  // namespace spf
