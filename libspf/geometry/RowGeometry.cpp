#include "libspf/geometry/RowGeometry.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>

namespace spf::rows
{
Axis principalAxis(const std::vector<P2>& pts)
{
	Axis a;
	if (pts.empty()) return a;
	for (const auto& p : pts)
	{
		a.centre.x += p.x;
		a.centre.y += p.y;
	}
	a.centre.x /= static_cast<double>(pts.size());
	a.centre.y /= static_cast<double>(pts.size());
	double sxx = 0, sxy = 0, syy = 0;
	for (const auto& p : pts)
	{
		const double dx = p.x - a.centre.x, dy = p.y - a.centre.y;
		sxx += dx * dx;
		sxy += dx * dy;
		syy += dy * dy;
	}
	if (sxx + syy <= 0) return a;
	// Direction of the largest eigenvalue of the 2x2 scatter matrix, in closed form.
	const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
	a.dir = {std::cos(theta), std::sin(theta)};
	return a;
}

std::vector<std::size_t> orderAlongAxis(const std::vector<P2>& pts, const Axis& axis)
{
	std::vector<std::size_t> idx(pts.size());
	std::iota(idx.begin(), idx.end(), 0);
	std::stable_sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) {
		return axis.along(pts[i]) < axis.along(pts[j]);
	});
	return idx;
}

namespace
{
/** Closest point of segment ab to p: {parameter in [0,1], distance}. */
std::pair<double, double> closestOnSegment(const P2& p, const P2& a, const P2& b)
{
	const double dx = b.x - a.x, dy = b.y - a.y;
	const double len2 = dx * dx + dy * dy;
	double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
	t = std::clamp(t, 0.0, 1.0);
	return {t, std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y)};
}
}  // namespace

double arcParameter(const P2& p, const std::vector<P2>& line)
{
	double best = std::numeric_limits<double>::infinity(), bestS = 0, s0 = 0;
	for (std::size_t i = 0; i + 1 < line.size(); ++i)
	{
		const double len = std::hypot(line[i + 1].x - line[i].x, line[i + 1].y - line[i].y);
		const auto [t, d] = closestOnSegment(p, line[i], line[i + 1]);
		if (d < best)
		{
			best = d;
			bestS = s0 + t * len;
		}
		s0 += len;
	}
	return bestS;
}

double distanceToPolyline(const P2& p, const std::vector<P2>& line)
{
	if (line.size() == 1) return std::hypot(p.x - line[0].x, p.y - line[0].y);
	double best = std::numeric_limits<double>::infinity();
	for (std::size_t i = 0; i + 1 < line.size(); ++i)
		best = std::min(best, closestOnSegment(p, line[i], line[i + 1]).second);
	return best;
}

namespace
{
/** Least-squares row line through pts: across = a + b·u + c·u² (c only with >= 5 points)
 * in the points' principal-axis frame; returns the distance function to that curve. */
class RowCurve
{
   public:
	explicit RowCurve(const std::vector<P2>& pts) : m_axis(principalAxis(pts))
	{
		m_terms = pts.size() >= 5 ? 3 : 2;
		// A centred and scaled abscissa keeps the normal equations well conditioned.
		for (const auto& p : pts) m_scale = std::max(m_scale, std::abs(m_axis.along(p)));
		if (m_scale <= 0) m_scale = 1;
		Eigen::MatrixXd A(pts.size(), m_terms);
		Eigen::VectorXd b(pts.size());
		for (std::size_t r = 0; r < pts.size(); ++r)
		{
			A.row(static_cast<Eigen::Index>(r)) = basis(pts[r]).transpose();
			b(static_cast<Eigen::Index>(r)) = m_axis.across(pts[r]);
		}
		m_coef = A.colPivHouseholderQr().solve(b);
	}
	/** Distance across the row (exact for the line; for the gentle curves of vineyard rows
	 * the vertical offset equals the normal distance to well below a millimetre). */
	double distance(const P2& p) const { return std::abs(basis(p).dot(m_coef) - m_axis.across(p)); }

   private:
	Eigen::VectorXd basis(const P2& p) const
	{
		const double u = m_axis.along(p) / m_scale;
		Eigen::VectorXd v(m_terms);
		for (int c = 0; c < m_terms; ++c) v(c) = std::pow(u, c);
		return v;
	}
	Axis m_axis;
	int m_terms = 2;
	double m_scale = 0;
	Eigen::VectorXd m_coef;
};

std::vector<P2> subset(const std::vector<P2>& pts, const std::vector<std::size_t>& idx, std::size_t skip)
{
	std::vector<P2> out;
	for (std::size_t k = 0; k < idx.size(); ++k)
		if (k != skip) out.push_back(pts[idx[k]]);
	return out;
}
}  // namespace

std::vector<OffRow> offRowPoints(const std::vector<P2>& pts, double maxDistance)
{
	std::vector<std::size_t> kept(pts.size());
	std::iota(kept.begin(), kept.end(), 0);
	std::vector<OffRow> rejected;
	constexpr std::size_t kNone = static_cast<std::size_t>(-1);
	while (kept.size() >= 3)
	{
		// The worst point of the fit through all, judged against the fit without it: an
		// outlier pulls the fit towards itself, and would look closer than it is.
		const RowCurve all(subset(pts, kept, kNone));
		std::size_t worst = 0;
		for (std::size_t k = 1; k < kept.size(); ++k)
			if (all.distance(pts[kept[k]]) > all.distance(pts[kept[worst]])) worst = k;
		const double d = RowCurve(subset(pts, kept, worst)).distance(pts[kept[worst]]);
		if (d <= maxDistance) break;
		rejected.push_back({kept[worst], d});
		kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(worst));
	}
	return rejected;
}

std::vector<double> trunkOffsetsInSpan(double span, double spacing, double clearance)
{
	std::vector<double> out;
	const double usable = span - 2.0 * clearance;
	// A millimetre's tolerance so that a span of exactly 2·clearance + k·spacing (as
	// designed) gets its k+1 trunks despite rounding in the surveyed coordinates.
	constexpr double kTol = 1e-3;
	if (spacing <= 0 || usable < -kTol) return out;
	const auto n = static_cast<int>(std::floor(std::max(0.0, usable) / spacing + kTol / spacing)) + 1;
	for (int k = 0; k < n; ++k) out.push_back(0.5 * span + (k - 0.5 * (n - 1)) * spacing);
	return out;
}

bool naturalLess(const std::string& a, const std::string& b)
{
	std::size_t i = 0, j = 0;
	while (i < a.size() && j < b.size())
	{
		const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
		const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
		if (da && db)
		{
			std::size_t ei = i, ej = j;
			while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
			while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
			// Compare digit runs as numbers without overflow: strip leading zeros, then
			// longer is larger, then lexicographic.
			std::size_t si = i, sj = j;
			while (si + 1 < ei && a[si] == '0') ++si;
			while (sj + 1 < ej && b[sj] == '0') ++sj;
			const auto la = ei - si, lb = ej - sj;
			if (la != lb) return la < lb;
			const int c = a.compare(si, la, b, sj, lb);
			if (c != 0) return c < 0;
			i = ei;
			j = ej;
		}
		else
		{
			if (a[i] != b[j]) return a[i] < b[j];
			++i;
			++j;
		}
	}
	if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
	return a < b;
}

}  // namespace spf::rows
