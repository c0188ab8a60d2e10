#include "libspf/frontend/RowFamily.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace spf::frontend
{
double RowFamily::offset(double x, double y) const
{
	if (!(spacing > 0)) return 0;
	const double u = nx * x + ny * y - phase;
	return std::abs(u - spacing * std::round(u / spacing));
}

namespace
{
struct DirectionFit
{
	int support = -1;
	double phase = 0;
};

// The best phase of lines with normal (cos, sin)(a) `spacing` apart: counts per 2 cm phase bin,
// summed over a circular window of +-tolerance through a prefix sum over the wrapped histogram.
DirectionFit fitDirection(const std::vector<Point2>& pts, double a, double spacing, double tolerance,
	std::vector<int>& hist, std::vector<int>& prefix)
{
	const int nb = int(hist.size());
	const double bin = spacing / nb, nx = std::cos(a) / bin, ny = std::sin(a) / bin;
	const int half = std::min(nb / 2, int(std::lround(tolerance / bin)));
	std::fill(hist.begin(), hist.end(), 0);
	// A whole number of periods added keeps the bin index positive (|u| < 1000 spacings).
	const double shift = 1000.0 * nb;
	for (const auto& p : pts) ++hist[std::size_t(long(nx * p.x + ny * p.y + shift) % nb)];
	prefix.assign(std::size_t(nb + 2 * half + 2), 0);
	for (int k = 0; k < nb + 2 * half + 1; ++k)
		prefix[std::size_t(k + 1)] = prefix[std::size_t(k)] + hist[std::size_t(((k - half) % nb + nb) % nb)];
	// Window sums; the phase is the middle of the run of windows holding the most (a row line a
	// few cm wide fills every window within +-tolerance of it alike).
	DirectionFit best;
	int first = 0;
	std::vector<int>& sums = hist;	// the counts are in the prefix sums now
	for (int j = 0; j < nb; ++j)
	{
		sums[std::size_t(j)] = prefix[std::size_t(j + 2 * half + 1)] - prefix[std::size_t(j)];
		if (sums[std::size_t(j)] > best.support) best.support = sums[std::size_t(j)], first = j;
	}
	int run = 1;
	while (run < nb && sums[std::size_t((first + run) % nb)] == best.support) ++run;
	best.phase = (first + 0.5 * (run - 1) + 0.5) * bin;
	return best;
}
}  // namespace

RowFamily fitRowFamily(const std::vector<Point2>& pts, double spacing, double tolerance)
{
	RowFamily best;
	best.spacing = spacing;
	if (pts.empty() || !(spacing > 0)) return best;
	constexpr double kBin = 0.02;
	std::vector<int> hist(std::size_t(std::max(1, int(std::lround(spacing / kBin))))), prefix;
	// Normals over half a turn in 5 degree steps, the best one refined in 1 degree steps.
	constexpr int kCoarse = 5;
	std::vector<int> coarse;
	int bestCoarse = 0;
	for (int deg = 0; deg < 180; deg += kCoarse)
	{
		coarse.push_back(fitDirection(pts, deg * M_PI / 180, spacing, tolerance, hist, prefix).support);
		if (coarse.back() > coarse[std::size_t(bestCoarse)]) bestCoarse = int(coarse.size()) - 1;
	}
	// Refined in 1 degree steps; of equally good directions the middle one.
	std::vector<DirectionFit> fine;
	std::size_t top = 0;
	for (int k = 0; k < 2 * kCoarse - 1; ++k)
	{
		const int deg = bestCoarse * kCoarse - kCoarse + 1 + k;
		fine.push_back(fitDirection(pts, deg * M_PI / 180, spacing, tolerance, hist, prefix));
		if (fine.back().support > fine[top].support) top = fine.size() - 1;
	}
	std::size_t last = top;
	while (last + 1 < fine.size() && fine[last + 1].support == fine[top].support) ++last;
	const std::size_t mid = (top + last) / 2;
	const double a = (bestCoarse * kCoarse - kCoarse + 1 + int(mid)) * M_PI / 180;
	best.support = fine[mid].support;
	best.phase = fine[mid].phase;
	best.nx = std::cos(a);
	best.ny = std::sin(a);
	// The rival: the best coarse direction more than 10 degrees from the chosen one.
	for (std::size_t k = 0; k < coarse.size(); ++k)
	{
		const int d = std::abs((int(k) - bestCoarse) * kCoarse);
		if (std::min(d, 180 - d) > 10) best.rivalSupport = std::max(best.rivalSupport, coarse[k]);
	}
	return best;
}

double mapRowSpacing(const MapGeometry& map)
{
	std::map<int, std::vector<const Landmark*>> rows;
	for (const auto& l : map.landmarks) rows[l.row].push_back(&l);
	// Mean row direction: the first-to-last landmark of each row, oriented alike.
	double dx = 0, dy = 0;
	for (const auto& [r, lms] : rows)
	{
		if (lms.size() < 2) continue;
		double ex = lms.back()->x - lms.front()->x, ey = lms.back()->y - lms.front()->y;
		if (ex * dx + ey * dy < 0) ex = -ex, ey = -ey;
		dx += ex, dy += ey;
	}
	const double len = std::hypot(dx, dy);
	if (rows.size() < 2 || len <= 0) return 0;
	const double nx = -dy / len, ny = dx / len;
	std::vector<double> offsets;
	for (const auto& [r, lms] : rows)
	{
		double s = 0;
		for (const auto* l : lms) s += nx * l->x + ny * l->y;
		offsets.push_back(s / double(lms.size()));
	}
	std::sort(offsets.begin(), offsets.end());
	std::vector<double> gaps;
	for (std::size_t k = 1; k < offsets.size(); ++k) gaps.push_back(offsets[k] - offsets[k - 1]);
	std::nth_element(gaps.begin(), gaps.begin() + long(gaps.size() / 2), gaps.end());
	return gaps[gaps.size() / 2];
}
}  // namespace spf::frontend
