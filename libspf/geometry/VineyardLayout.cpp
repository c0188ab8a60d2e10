#include "libspf/geometry/VineyardLayout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "libspf/core/Error.h"
#include "libspf/geometry/RowGeometry.h"

namespace spf
{
namespace
{
Eigen::Vector2d perpendicular(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

std::string rowLabel(const MapGeometry& map, int row)
{
	if (row >= 0 && static_cast<std::size_t>(row) < map.rowNames.size()) return map.rowNames[row];
	return "row index " + std::to_string(row);
}
}  // namespace

VineyardLayout::VineyardLayout(const MapGeometry& map)
{
	std::map<int, std::vector<Eigen::Vector2d>> byRow;
	for (const auto& lm : map.landmarks) byRow[lm.row].emplace_back(lm.x, lm.y);
	if (byRow.size() < 2)
		throw Error("vineyard layout: the map has " + std::to_string(byRow.size()) + " row(s); corridors need at least 2");

	for (const auto& [row, pts] : byRow)
	{
		std::vector<rows::P2> p2;
		for (const auto& p : pts) p2.push_back({p.x(), p.y()});
		const rows::Axis axis = rows::principalAxis(p2);
		double lo = 0, hi = 0;
		for (const auto& p : p2)
		{
			lo = std::min(lo, axis.along(p));
			hi = std::max(hi, axis.along(p));
		}
		if (pts.size() < 2 || !(hi - lo > 1e-9))
			throw Error("vineyard layout: " + rowLabel(map, row) + " has fewer than 2 distinct landmarks");
		RowLine r;
		r.row = row;
		r.centre = Eigen::Vector2d(axis.centre.x, axis.centre.y);
		r.dir = Eigen::Vector2d(axis.dir.x, axis.dir.y).normalized();
		m_rows.push_back(r);
	}
	// One row axis for all rows: orient every direction like the first, then order the rows
	// across the vineyard along the mean normal.
	Eigen::Vector2d axis = Eigen::Vector2d::Zero();
	for (auto& r : m_rows)
	{
		if (r.dir.dot(m_rows.front().dir) < 0) r.dir = -r.dir;
		axis += r.dir;
	}
	axis.normalize();
	const Eigen::Vector2d n = perpendicular(axis);
	std::sort(m_rows.begin(), m_rows.end(), [&](const RowLine& a, const RowLine& b) {
		return n.dot(a.centre) < n.dot(b.centre);
	});
	for (auto& r : m_rows)
	{
		r.normal = perpendicular(r.dir);
		r.alongMin = std::numeric_limits<double>::infinity();
		r.alongMax = -std::numeric_limits<double>::infinity();
		for (const auto& p : byRow[r.row])
		{
			const double u = r.dir.dot(p - r.centre);
			r.alongMin = std::min(r.alongMin, u);
			r.alongMax = std::max(r.alongMax, u);
		}
	}
}

double VineyardLayout::signedOffset(std::size_t k, const Eigen::Vector2d& p) const
{
	const auto& r = m_rows.at(k);
	return r.normal.dot(p - r.centre);
}

std::size_t VineyardLayout::nearestRow(const Eigen::Vector2d& p) const
{
	std::size_t best = 0;
	double bestDist = std::abs(signedOffset(0, p));
	for (std::size_t k = 1; k < m_rows.size(); ++k)
	{
		const double d = std::abs(signedOffset(k, p));
		if (d < bestDist)
		{
			bestDist = d;
			best = k;
		}
	}
	return best;
}

std::size_t VineyardLayout::corridor(const Eigen::Vector2d& p) const
{
	std::size_t c = 0;
	for (std::size_t k = 0; k < m_rows.size(); ++k)
		if (signedOffset(k, p) >= 0) c = k + 1;
	return c;
}

double VineyardLayout::centreLineOffset(std::size_t c, const Eigen::Vector2d& p) const
{
	const std::size_t R = m_rows.size();
	if (c > R) throw Error("vineyard layout: corridor " + std::to_string(c) + " does not exist");
	if (c == 0)
	{
		const double o0 = signedOffset(0, p), o1 = signedOffset(1, p);
		return o0 + 0.5 * (o0 - o1);  // half the local spacing before the first row
	}
	if (c == R)
	{
		const double oa = signedOffset(R - 2, p), ob = signedOffset(R - 1, p);
		return ob - 0.5 * (oa - ob);
	}
	return 0.5 * (signedOffset(c - 1, p) + signedOffset(c, p));
}

bool VineyardLayout::beyondRowEnds(std::size_t c, const Eigen::Vector2d& p, double margin) const
{
	const std::size_t R = m_rows.size();
	if (c > R) throw Error("vineyard layout: corridor " + std::to_string(c) + " does not exist");
	auto within = [&](std::size_t k) {
		const auto& r = m_rows[k];
		const double u = r.dir.dot(p - r.centre);
		return u >= r.alongMin - margin && u <= r.alongMax + margin;
	};
	if (c > 0 && within(c - 1)) return false;
	if (c < R && within(c)) return false;
	return true;
}
}  // namespace spf
