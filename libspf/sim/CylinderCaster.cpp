#include "libspf/sim/CylinderCaster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "libspf/core/Error.h"

namespace spf::sim
{
double rayCircleEntry(double ox, double oy, double dx, double dy, const Circle& c)
{
	const double px = ox - c.x, py = oy - c.y;
	const double cc = px * px + py * py - c.r * c.r;
	if (cc <= 0) return -1;	 // origin inside (or on) the circle
	const double b = px * dx + py * dy;
	if (b >= 0) return -1;	// moving away from the centre
	const double disc = b * b - cc;
	if (disc < 0) return -1;
	// Numerically stable root: t = cc / (-b + sqrt(disc)) equals -b - sqrt(disc).
	return cc / (-b + std::sqrt(disc));
}

CylinderCaster::CylinderCaster(std::vector<Circle> circles, double cellSize)
	: m_circles(std::move(circles)), m_cell(cellSize)
{
	if (!(cellSize > 0)) throw Error("CylinderCaster: cell size must be positive");
	if (m_circles.empty())
	{
		m_nx = m_ny = 0;
		return;
	}
	double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
	for (const auto& c : m_circles)
	{
		if (!(c.r > 0) || !std::isfinite(c.x) || !std::isfinite(c.y))
			throw Error("CylinderCaster: circle with a non-positive radius or non-finite centre");
		x0 = std::min(x0, c.x - c.r), y0 = std::min(y0, c.y - c.r);
		x1 = std::max(x1, c.x + c.r), y1 = std::max(y1, c.y + c.r);
	}
	m_x0 = x0;
	m_y0 = y0;
	m_nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / m_cell)));
	m_ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / m_cell)));
	if (static_cast<double>(m_nx) * m_ny > 5e7) throw Error("CylinderCaster: world too large for the grid cell size");
	auto cellRange = [&](const Circle& c, int& ix0, int& iy0, int& ix1, int& iy1) {
		ix0 = std::clamp(static_cast<int>(std::floor((c.x - c.r - m_x0) / m_cell)), 0, m_nx - 1);
		iy0 = std::clamp(static_cast<int>(std::floor((c.y - c.r - m_y0) / m_cell)), 0, m_ny - 1);
		ix1 = std::clamp(static_cast<int>(std::floor((c.x + c.r - m_x0) / m_cell)), 0, m_nx - 1);
		iy1 = std::clamp(static_cast<int>(std::floor((c.y + c.r - m_y0) / m_cell)), 0, m_ny - 1);
	};
	std::vector<std::uint32_t> counts(static_cast<std::size_t>(m_nx) * m_ny + 1, 0);
	for (const auto& c : m_circles)
	{
		int ix0, iy0, ix1, iy1;
		cellRange(c, ix0, iy0, ix1, iy1);
		for (int iy = iy0; iy <= iy1; ++iy)
			for (int ix = ix0; ix <= ix1; ++ix) ++counts[static_cast<std::size_t>(iy) * m_nx + ix + 1];
	}
	for (std::size_t i = 1; i < counts.size(); ++i) counts[i] += counts[i - 1];
	m_cellStart = counts;
	m_cellItems.resize(counts.back());
	std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
	for (std::uint32_t k = 0; k < m_circles.size(); ++k)
	{
		int ix0, iy0, ix1, iy1;
		cellRange(m_circles[k], ix0, iy0, ix1, iy1);
		for (int iy = iy0; iy <= iy1; ++iy)
			for (int ix = ix0; ix <= ix1; ++ix) m_cellItems[fill[static_cast<std::size_t>(iy) * m_nx + ix]++] = k;
	}
}

template <class Visit>
void CylinderCaster::traverse(double ox, double oy, double dx, double dy, double maxRange, Visit&& visit) const
{
	if (m_nx == 0) return;
	// Clip the ray [0, maxRange] to the grid's bounding box.
	const double bx1 = m_x0 + m_nx * m_cell, by1 = m_y0 + m_ny * m_cell;
	double t0 = 0, t1 = maxRange;
	auto clip = [&](double o, double d, double lo, double hi) {
		if (std::abs(d) < 1e-300) return o >= lo && o <= hi;
		double a = (lo - o) / d, b = (hi - o) / d;
		if (a > b) std::swap(a, b);
		t0 = std::max(t0, a);
		t1 = std::min(t1, b);
		return t0 <= t1;
	};
	if (!clip(ox, dx, m_x0, bx1) || !clip(oy, dy, m_y0, by1)) return;
	const double sx = ox + t0 * dx, sy = oy + t0 * dy;
	int ix = std::clamp(static_cast<int>(std::floor((sx - m_x0) / m_cell)), 0, m_nx - 1);
	int iy = std::clamp(static_cast<int>(std::floor((sy - m_y0) / m_cell)), 0, m_ny - 1);
	const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
	const double inf = std::numeric_limits<double>::infinity();
	double tMaxX = inf, tMaxY = inf, tDeltaX = inf, tDeltaY = inf;
	if (dx != 0)
	{
		const double nextX = m_x0 + (ix + (dx > 0 ? 1 : 0)) * m_cell;
		tMaxX = (nextX - ox) / dx;
		tDeltaX = m_cell / std::abs(dx);
	}
	if (dy != 0)
	{
		const double nextY = m_y0 + (iy + (dy > 0 ? 1 : 0)) * m_cell;
		tMaxY = (nextY - oy) / dy;
		tDeltaY = m_cell / std::abs(dy);
	}
	for (;;)
	{
		const double tExit = std::min(tMaxX, tMaxY);
		if (!visit(static_cast<std::size_t>(iy) * m_nx + ix, tExit)) return;
		if (tExit >= t1) return;
		if (tMaxX < tMaxY)
		{
			ix += stepX;
			tMaxX += tDeltaX;
		}
		else
		{
			iy += stepY;
			tMaxY += tDeltaY;
		}
		if (ix < 0 || iy < 0 || ix >= m_nx || iy >= m_ny) return;
	}
}

CircleHit CylinderCaster::cast(double ox, double oy, double dx, double dy, double maxRange) const
{
	CircleHit best;
	best.range = std::numeric_limits<double>::infinity();
	traverse(ox, oy, dx, dy, maxRange, [&](std::size_t cell, double tExit) {
		for (std::uint32_t i = m_cellStart[cell]; i < m_cellStart[cell + 1]; ++i)
		{
			const std::uint32_t k = m_cellItems[i];
			const double t = rayCircleEntry(ox, oy, dx, dy, m_circles[k]);
			if (t < 0 || t > maxRange) continue;
			if (t < best.range || (t == best.range && static_cast<int>(k) < best.id))
			{
				best.hit = true;
				best.range = t;
				best.id = static_cast<int>(k);
			}
		}
		// A hit's entry point lies in a cell the circle is registered in, so once the best hit
		// is no farther than this cell's exit no later cell can hold a nearer one.
		return !(best.hit && best.range < tExit);
	});
	if (best.hit) best.id = m_circles[best.id].id;
	else
		best.range = 0;
	return best;
}

void CylinderCaster::castAll(
	double ox, double oy, double dx, double dy, double maxRange, std::vector<CircleHit>& out) const
{
	out.clear();
	std::vector<std::pair<double, std::uint32_t>> hits;
	traverse(ox, oy, dx, dy, maxRange, [&](std::size_t cell, double) {
		for (std::uint32_t i = m_cellStart[cell]; i < m_cellStart[cell + 1]; ++i)
		{
			const std::uint32_t k = m_cellItems[i];
			const double t = rayCircleEntry(ox, oy, dx, dy, m_circles[k]);
			if (t >= 0 && t <= maxRange) hits.emplace_back(t, k);
		}
		return true;
	});
	std::sort(hits.begin(), hits.end());
	hits.erase(std::unique(hits.begin(), hits.end()), hits.end());	// circles spanning cells
	for (const auto& [t, k] : hits) out.push_back({true, t, m_circles[k].id});
}

CircleHit CylinderCaster::castBruteForce(double ox, double oy, double dx, double dy, double maxRange) const
{
	CircleHit best;
	for (std::size_t k = 0; k < m_circles.size(); ++k)
	{
		const double t = rayCircleEntry(ox, oy, dx, dy, m_circles[k]);
		if (t < 0 || t > maxRange) continue;
		if (!best.hit || t < best.range)
		{
			best.hit = true;
			best.range = t;
			best.id = m_circles[k].id;
		}
	}
	return best;
}
}  // namespace spf::sim
