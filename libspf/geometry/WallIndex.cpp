#include "libspf/geometry/WallIndex.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>

#include "libspf/core/Error.h"

// Correctness of the early stop (why the grid returns exactly what brute force returns):
// every wall is registered in every cell that comes within `margin` of it, and margin is far
// larger than the kernel's tolerances and the rounding of the traversal. A wall hit at range
// t lies within a few 1e-9 m of the ray point at t, so once every cell along [0, tExit] has
// been tested, any wall not yet tested can only be hit beyond tExit + margin. The traversal
// therefore stops at the first cell whose best hit is no farther than its exit, and ties in
// range (a ray through the vertex of two walls) are all seen and resolved by wall index.

namespace spf
{
namespace
{
constexpr double kBaseMargin = 1e-6;  // [m]

// Does the segment (x0,y0)-(x1,y1) touch the box [bx0,bx1]x[by0,by1]? (Liang-Barsky clip)
bool segmentTouchesBox(
	double x0, double y0, double x1, double y1, double bx0, double by0, double bx1, double by1)
{
	double tLo = 0.0, tHi = 1.0;
	const double dx = x1 - x0, dy = y1 - y0;
	const double p[4] = {-dx, dx, -dy, dy};
	const double q[4] = {x0 - bx0, bx1 - x0, y0 - by0, by1 - y0};
	for (int i = 0; i < 4; ++i)
	{
		if (p[i] == 0.0)
		{
			if (q[i] < 0.0) return false;
			continue;
		}
		const double r = q[i] / p[i];
		if (p[i] < 0.0)
			tLo = std::max(tLo, r);
		else
			tHi = std::min(tHi, r);
		if (tLo > tHi) return false;
	}
	return true;
}

inline bool betterHit(double t, int wall, double bestT, int bestWall)
{
	return (t < bestT) | ((t == bestT) & (wall < bestWall));
}

inline bool finite(double v) { return std::isfinite(v); }

// Per-axis setup of a cast: the part of the ray o + t*d inside the slab [lo, hi] of the
// grid box, and the Amanatides-Woo state (step direction, the ray parameter at which the
// ray leaves the current cell on this axis, the parameter length of one cell). Divisions
// are replaced by one reciprocal; the traversal only has to be right to within the
// registration margin, the ranges themselves come from the kernel.
struct AxisWalk
{
	int step = 0;
	double inv = 0;	 //!< 1 / d
	// "Never" on an axis the ray does not move along: finite, so that the arithmetic
	// stepping of the traversal never computes 0 * infinity.
	double tMax = 1e300;
	double tDelta = 1e300;
};

// Narrows [tEnter, tLeave] to the slab; false when the ray never is in it (parallel to the
// slab and outside). Written without branches on the sign of d (unpredictable).
// Below this a direction component counts as 0 for the traversal: the ray moves less
// than the registration margin along that axis (and 1 / d stays finite).
constexpr double kTinyComponent = 1e-100;

bool clipToSlab(double d, double o, double lo, double hi, AxisWalk& a, double& tEnter, double& tLeave)
{
	if (std::abs(d) < kTinyComponent) return o >= lo && o <= hi;
	a.inv = 1.0 / d;
	const double t0 = (lo - o) * a.inv, t1 = (hi - o) * a.inv;
	tEnter = std::max(std::min(t0, t1), tEnter);
	tLeave = std::min(std::max(t0, t1), tLeave);
	return true;
}

void startAxis(double d, double o, double gridMin, int cellIdx, double cell, AxisWalk& a)
{
	if (std::abs(d) < kTinyComponent) return;	// never steps on this axis
	const bool up = d > 0.0;
	a.step = up ? 1 : -1;
	a.tDelta = cell * std::abs(a.inv);
	a.tMax = (gridMin + (cellIdx + int(up)) * cell - o) * a.inv;
}

// Pseudo-angle of the direction (x, y) != 0 in [0, 4]: increases with the angle CCW from +x,
// one unit per quadrant, and changes by at most the change in angle (its derivative is
// 1 / (|cos| + |sin|)^2, between 1/2 and 1), so an interval of angles padded by p radians
// maps into the interval of pseudo-angles padded by p. A division instead of an atan2.
inline double pseudoAngle(double x, double y)
{
	if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
	return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// Direction bins of castFan: a power of two, so that a bin is `pseudo-angle * scale` masked.
constexpr int kFanBins = 256;
constexpr double kFanBinScale = kFanBins / 4.0;
// Walls nearer the origin than this many margins are candidates for every direction: the
// rays that touch them are not confined to the walls' direction interval.
constexpr double kFanNearMargins = 1e4;
// castFan gathers the walls of the cells within maxRange; above this many cells (very long
// rays, tiny cells) single casts are used instead.
constexpr std::size_t kFanMaxCells = 16384;
// Below this many rays in a fan, gathering the walls costs more than it saves.
constexpr std::size_t kFanMinRays = 16;

// Cell of a coordinate already inside the grid box (up to rounding): truncation is floor
// for the non-negative values and the clamp takes care of the rest (std::floor is a
// library call on baseline x86-64).
inline int cellOf(double v, double gridMin, double invCell, int n)
{
	return std::clamp(int((v - gridMin) * invCell), 0, n - 1);
}
}  // namespace

namespace
{
/** The bounding box of the walls and the longest wall's length; non-finite walls are errors. */
struct WallExtent
{
	double minX = std::numeric_limits<double>::infinity(), minY = minX;
	double maxX = -minX, maxY = -minX, maxLen = 0.0;
};

WallExtent measureWalls(const std::vector<Wall>& walls)
{
	WallExtent e;
	for (std::size_t i = 0; i < walls.size(); ++i)
	{
		const Wall& w = walls[i];
		if (!finite(w.x0) || !finite(w.y0) || !finite(w.x1) || !finite(w.y1))
			throw Error("WallIndex: wall " + std::to_string(i) + " has a non-finite coordinate");
		e.minX = std::min({e.minX, w.x0, w.x1});
		e.maxX = std::max({e.maxX, w.x0, w.x1});
		e.minY = std::min({e.minY, w.y0, w.y1});
		e.maxY = std::max({e.maxY, w.y0, w.y1});
		e.maxLen = std::max(e.maxLen, std::hypot(w.x1 - w.x0, w.y1 - w.y0));
	}
	return e;
}
}  // namespace

WallIndex::WallIndex(const std::vector<Wall>& walls, double cellSize)
{
	if (!(cellSize > 0.0) || !std::isfinite(cellSize))
		throw Error("WallIndex: the cell size must be a positive number of metres");
	if (walls.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
		throw Error("WallIndex: too many walls");
	const WallExtent e = measureWalls(walls);
	m_wallClass.reserve(walls.size());
	for (const Wall& w : walls) m_wallClass.push_back(w.cls);
	if (walls.empty()) return;

	// Registration margin: covers the kernel's endpoint tolerance on the longest wall, its
	// collinearity tolerance and rounding, with a wide safety factor.
	m_margin = kBaseMargin + 4.0 * raykernel::kEndpointTol * e.maxLen;
	m_maxLen = e.maxLen;
	chooseGrid(e.minX, e.minY, e.maxX - e.minX, e.maxY - e.minY, cellSize);
	registerWalls(walls);
}

void WallIndex::chooseGrid(double minX, double minY, double width, double height, double cellSize)
{
	// The grid box leaves half a cell (at least 2 margins) around the walls, so that no hit
	// can lie outside it; the cell doubles until the grid fits kMaxCells.
	for (double cell = cellSize;; cell *= 2.0)
	{
		const double pad = std::max(0.5 * cell, 2.0 * m_margin);
		const double nx = std::ceil((width + 2 * pad) / cell), ny = std::ceil((height + 2 * pad) / cell);
		if (nx * ny > double(kMaxCells)) continue;
		m_cell = cell;
		m_invCell = 1.0 / cell;
		m_nx = std::max(1, int(nx));
		m_ny = std::max(1, int(ny));
		m_minX = minX - pad;
		m_minY = minY - pad;
		m_maxX = m_minX + m_nx * cell;
		m_maxY = m_minY + m_ny * cell;
		return;
	}
}

void WallIndex::registerWalls(const std::vector<Wall>& walls)
{
	const double margin = m_margin;
	auto cellRange = [&](double lo, double hi, double origin, int n) {
		const int a = std::clamp(int(std::floor((lo - margin - origin) * m_invCell)), 0, n - 1);
		const int b = std::clamp(int(std::floor((hi + margin - origin) * m_invCell)), 0, n - 1);
		return std::pair<int, int>(a, b);
	};
	// Every cell whose box, grown by the margin, the wall touches.
	auto forEachCell = [&](const Wall& w, auto&& fn) {
		const auto [ix0, ix1] = cellRange(std::min(w.x0, w.x1), std::max(w.x0, w.x1), m_minX, m_nx);
		const auto [iy0, iy1] = cellRange(std::min(w.y0, w.y1), std::max(w.y0, w.y1), m_minY, m_ny);
		for (int iy = iy0; iy <= iy1; ++iy)
			for (int ix = ix0; ix <= ix1; ++ix)
			{
				const double bx0 = m_minX + ix * m_cell - margin, by0 = m_minY + iy * m_cell - margin;
				if (segmentTouchesBox(
						w.x0, w.y0, w.x1, w.y1, bx0, by0, bx0 + m_cell + 2 * margin,
						by0 + m_cell + 2 * margin))
					fn(std::size_t(iy) * m_nx + ix);
			}
	};

	// Counting pass, then fill: each cell's entries contiguous, in wall order.
	const std::size_t nCells = std::size_t(m_nx) * m_ny;
	std::vector<std::uint32_t> counts(nCells + 1, 0);
	for (const Wall& w : walls) forEachCell(w, [&](std::size_t c) { ++counts[c + 1]; });
	for (std::size_t c = 0; c < nCells; ++c) counts[c + 1] += counts[c];
	if (counts[nCells] > std::numeric_limits<std::uint32_t>::max() / 2)
		throw Error("WallIndex: too many wall/cell registrations; use a larger cell size");
	m_cellStart = counts;
	m_entries.resize(counts[nCells]);
	std::vector<std::uint32_t> next(counts.begin(), counts.end() - 1);
	m_segments.reserve(walls.size());
	for (std::size_t i = 0; i < walls.size(); ++i)
	{
		const Wall& w = walls[i];
		m_segments.push_back(raykernel::makeSegment(w.x0, w.y0, w.x1, w.y1));
		forEachCell(w, [&](std::size_t c) { m_entries[next[c]++] = std::uint32_t(i); });
	}
}

RayHit WallIndex::cast(double ox, double oy, double angle, double maxRange) const
{
	return castDirection(ox, oy, std::cos(angle), std::sin(angle), maxRange);
}

RayHit WallIndex::castDirection(double ox, double oy, double dx, double dy, double maxRange) const
{
	RayHit out;
	out.range = maxRange;
	if (m_nx == 0 || !(maxRange >= 0.0) || !finite(ox) || !finite(oy) || !finite(dx) ||
		!finite(dy))
		return out;

	AxisWalk ax, ay;
	double tLeave = maxRange;
	int ix, iy;
	const bool originInside =
		(ox >= m_minX) & (ox <= m_maxX) & (oy >= m_minY) & (oy <= m_maxY);
	if (__builtin_expect(originInside, 1))
	{
		// The usual case, a sensor inside its map: the first cell is the origin's, found
		// without waiting for the reciprocals (the first cell's walls are tested while they
		// are computed). The walk ends at maxRange or at the grid's edge.
		ix = cellOf(ox, m_minX, m_invCell, m_nx);
		iy = cellOf(oy, m_minY, m_invCell, m_ny);
		if (std::abs(dx) >= kTinyComponent) ax.inv = 1.0 / dx;
		if (std::abs(dy) >= kTinyComponent) ay.inv = 1.0 / dy;
	}
	else
	{
		// Clip [0, maxRange] to the grid box: outside it there is nothing to hit.
		double tEnter = 0.0;
		if (!clipToSlab(dx, ox, m_minX, m_maxX, ax, tEnter, tLeave) ||
			!clipToSlab(dy, oy, m_minY, m_maxY, ay, tEnter, tLeave) || tEnter > tLeave)
			return out;
		ix = cellOf(ox + tEnter * dx, m_minX, m_invCell, m_nx);
		iy = cellOf(oy + tEnter * dy, m_minY, m_invCell, m_ny);
	}

	// Amanatides-Woo traversal from the first cell.
	startAxis(dx, ox, m_minX, ix, m_cell, ax);
	startAxis(dy, oy, m_minY, iy, m_cell, ay);
	const int stepX = ax.step, stepY = ay.step;
	const double tDeltaX = ax.tDelta, tDeltaY = ay.tDelta;
	double tMaxX = ax.tMax, tMaxY = ay.tMax;

	double bestT = raykernel::kNoHit;
	int bestWall = -1;
	const std::uint32_t* const entries = m_entries.data();
	const raykernel::Segment* const segments = m_segments.data();
	const std::uint32_t* const starts = m_cellStart.data();
	std::ptrdiff_t c = std::ptrdiff_t(iy) * m_nx + ix;
	const std::ptrdiff_t cellStepX = stepX, cellStepY = std::ptrdiff_t(stepY) * m_nx;
	for (;;)
	{
		for (std::uint32_t k = starts[c], end = starts[c + 1]; k < end; ++k)
		{
			const int wall = int(entries[k]);
			const double t = raykernel::intersect(ox, oy, dx, dy, maxRange, segments[wall]);
			if (t < bestT || (t == bestT && t != raykernel::kNoHit && wall < bestWall))
			{
				bestT = t;
				bestWall = wall;
			}
		}
		const double tExit = std::min(tMaxX, tMaxY);
		if (bestT <= tExit || tExit >= tLeave) break;
		// Next cell, without a branch on the axis (as unpredictable as the ray's slope).
		const bool alongX = tMaxX < tMaxY;
		ix += alongX ? stepX : 0;
		iy += alongX ? 0 : stepY;
		c += alongX ? cellStepX : cellStepY;
		tMaxX += alongX ? tDeltaX : 0.0;
		tMaxY += alongX ? 0.0 : tDeltaY;
		if ((unsigned(ix) >= unsigned(m_nx)) | (unsigned(iy) >= unsigned(m_ny))) break;
	}
	return hitOf(bestWall, bestT, maxRange);
}

RayHit WallIndex::hitOf(int wall, double t, double maxRange) const
{
	RayHit h;
	h.range = maxRange;
	if (wall >= 0)
	{
		h.hit = true;
		h.range = t;
		h.wall = wall;
		h.cls = m_wallClass[std::size_t(wall)];
	}
	return h;
}

// castFan: why it returns exactly what castDirection (and brute force) returns.
// It evaluates, per ray, the same kernel on a subset of the walls and keeps the smallest
// range, ties to the lowest wall index; the subset holds every wall the kernel can report a
// hit on for that ray, and the walls left out after the early stop cannot do better:
//  - gathering: a hit at range t <= maxRange lies within a margin of the ray point at t, so
//    the wall is registered in a cell within maxRange (plus the bound on rounding below) of
//    the origin; all those cells are gathered;
//  - directions: a wall at distance dist from the origin can only be hit by directions
//    within its angular interval as seen from the origin, widened by 2 margin / dist
//    (the kernel's endpoint tolerance and rounding move the contact point by far less than
//    a margin); walls nearer than kFanNearMargins margins are kept for every direction;
//  - early stop: dmin is a lower bound of any range the kernel can compute for the wall,
//    rounding included (for a ray at angle a to a wall, the computed range is off by at most
//    ~5e-16 (|p - o| + t) / sin a, and sin a > 1e-12 outside the kernel's parallel case); a
//    bin's walls are in ascending dmin, so once dmin exceeds the best range, no later wall
//    can hit nearer or tie.
void WallIndex::castFan(double ox, double oy, const double* dx, const double* dy, std::size_t n,
						double maxRange, RayHit* out, FanScratch& fs) const
{
	// Reach of the gathering: maxRange plus the rounding bound of the early stop.
	const double reach = maxRange * 1.003 + 0.002 * m_maxLen + 4.0 * m_margin;
	const bool usable = m_nx > 0 && maxRange >= 0.0 && finite(maxRange) && finite(ox) && finite(oy);
	int ix0 = 0, ix1 = -1, iy0 = 0, iy1 = -1;
	if (usable)
	{
		auto span = [&](double o, double gridMin, double gridMax, int nCells, int& a, int& b) {
			if (o + reach < gridMin || o - reach > gridMax) return;	 // nothing within reach
			a = cellOf(std::max(o - reach, gridMin), gridMin, m_invCell, nCells);
			b = cellOf(std::min(o + reach, gridMax), gridMin, m_invCell, nCells);
		};
		span(ox, m_minX, m_maxX, m_nx, ix0, ix1);
		span(oy, m_minY, m_maxY, m_ny, iy0, iy1);
	}
	const std::size_t boxCells =
		(ix1 >= ix0 && iy1 >= iy0) ? std::size_t(ix1 - ix0 + 1) * std::size_t(iy1 - iy0 + 1) : 0;
	if (!usable || n < kFanMinRays || boxCells > kFanMaxCells)
	{
		for (std::size_t i = 0; i < n; ++i) out[i] = castDirection(ox, oy, dx[i], dy[i], maxRange);
		return;
	}

	// Gather the walls within reach, once each.
	if (fs.stamp.size() != m_wallClass.size())
	{
		fs.stamp.assign(m_wallClass.size(), 0);
		fs.generation = 0;
	}
	if (++fs.generation == 0)
	{
		std::fill(fs.stamp.begin(), fs.stamp.end(), 0);
		fs.generation = 1;
	}
	fs.candidates.clear();
	fs.order.clear();
	const double nearDist = kFanNearMargins * m_margin;
	for (int iy = iy0; iy <= iy1; ++iy)
		for (int ix = ix0; ix <= ix1; ++ix)
		{
			const std::size_t c = std::size_t(iy) * m_nx + ix;
			for (std::uint32_t k = m_cellStart[c], end = m_cellStart[c + 1]; k < end; ++k)
			{
				const std::uint32_t w = m_entries[k];
				if (fs.stamp[w] == fs.generation) continue;
				fs.stamp[w] = fs.generation;
				const raykernel::Segment& g = m_segments[w];
				const double ax = g.px - ox, ay = g.py - oy, bx = ax + g.ex, by = ay + g.ey;
				const double len2 = g.ex * g.ex + g.ey * g.ey;
				const double u =
					len2 > 0.0 ? std::clamp(-(ax * g.ex + ay * g.ey) / len2, 0.0, 1.0) : 0.0;
				// (sqrt, not hypot: map coordinates cannot overflow a square, and the bound
				// below leaves a thousandth of slack for the rounding.)
				const double cx = ax + u * g.ex, cy = ay + u * g.ey;
				const double dist = std::sqrt(cx * cx + cy * cy);
				FanScratch::Candidate cand{};
				cand.wall = w;
				cand.dmin = dist * (1.0 - 1e-3) - 2.0 * m_margin - 1e-3 * std::sqrt(ax * ax + ay * ay);
				if (cand.dmin > maxRange) continue;	 // out of range whatever the direction
				cand.everyDirection = dist <= nearDist;
				if (!cand.everyDirection)
				{
					const double p0 = pseudoAngle(ax, ay), p1 = pseudoAngle(bx, by);
					// The segment subtends less than half a turn: from p0 counter-clockwise
					// to p1 if the cross product is positive, else from p1 to p0. (Should
					// rounding contradict it, the interval is the complement, which is
					// larger: still conservative.)
					const bool ccw = ax * by - ay * bx >= 0.0;
					double lo = ccw ? p0 : p1, width = ccw ? p1 - p0 : p0 - p1;
					if (width < 0.0) width += 4.0;
					const double pad = 2.0 * m_margin / (dist - m_margin) + 1e-9;
					cand.lo = lo - pad;
					cand.width = width + 2.0 * pad;
					cand.everyDirection = cand.width >= 4.0;
				}
				// Its sort key: the bound rounded down to a float (still a lower bound; ranges
				// are >= 0, so a negative bound counts as 0), whose bits order like its value,
				// above the candidate's position.
				float bound = cand.dmin > 0.0 ? float(cand.dmin) : 0.0f;
				if (double(bound) > cand.dmin && bound > 0.0f) bound = std::nextafter(bound, 0.0f);
				cand.dmin = bound;
				std::uint32_t bits;
				std::memcpy(&bits, &bound, sizeof bits);
				fs.order.push_back((std::uint64_t(bits) << 32) | std::uint64_t(fs.candidates.size()));
				fs.candidates.push_back(cand);
			}
		}
	std::sort(fs.order.begin(), fs.order.end());  // ascending dmin

	// Sort them into direction bins (counting pass, then fill), each bin in ascending dmin.
	auto forEachBin = [](const FanScratch::Candidate& cand, auto&& fn) {
		if (cand.everyDirection)
		{
			for (int b = 0; b < kFanBins; ++b) fn(b);
			return;
		}
		const long first = long(std::floor(cand.lo * kFanBinScale));
		const long last = long(std::floor((cand.lo + cand.width) * kFanBinScale));
		const long count = std::min<long>(last - first + 1, kFanBins);
		for (long b = first; b < first + count; ++b) fn(int(b & (kFanBins - 1)));
	};
	fs.binStart.assign(kFanBins + 1, 0);
	for (const auto& cand : fs.candidates) forEachBin(cand, [&](int b) { ++fs.binStart[b + 1]; });
	for (int b = 0; b < kFanBins; ++b) fs.binStart[b + 1] += fs.binStart[b];
	fs.binFill.assign(fs.binStart.begin(), fs.binStart.end() - 1);
	fs.binWall.resize(fs.binStart[kFanBins]);
	fs.binDmin.resize(fs.binStart[kFanBins]);
	for (const std::uint64_t key : fs.order)
	{
		const FanScratch::Candidate& cand = fs.candidates[std::size_t(key & 0xffffffffu)];
		forEachBin(cand, [&](int b) {
			const std::uint32_t at = fs.binFill[b]++;
			fs.binWall[at] = cand.wall;
			fs.binDmin[at] = cand.dmin;
		});
	}

	const raykernel::Segment* const segments = m_segments.data();
	for (std::size_t i = 0; i < n; ++i)
	{
		const double rdx = dx[i], rdy = dy[i];
		// Only unit directions are binned (the bounds above assume them).
		if (!(std::abs(rdx * rdx + rdy * rdy - 1.0) <= 1e-12))
		{
			out[i] = castDirection(ox, oy, rdx, rdy, maxRange);
			continue;
		}
		const int bin = int(pseudoAngle(rdx, rdy) * kFanBinScale) & (kFanBins - 1);
		double bestT = raykernel::kNoHit;
		int bestWall = -1;
		for (std::uint32_t k = fs.binStart[bin], end = fs.binStart[bin + 1]; k < end; ++k)
		{
			if (fs.binDmin[k] > bestT) break;
			const int wall = int(fs.binWall[k]);
			const double t = raykernel::intersect(ox, oy, rdx, rdy, maxRange, segments[wall]);
			if (t < bestT || (t == bestT && t != raykernel::kNoHit && wall < bestWall))
			{
				bestT = t;
				bestWall = wall;
			}
		}
		out[i] = hitOf(bestWall, bestT, maxRange);
	}
}

RayHit castRayBruteForce(
	const std::vector<Wall>& walls, double ox, double oy, double angle, double maxRange)
{
	RayHit out;
	out.range = maxRange;
	if (!(maxRange >= 0.0) || !finite(ox) || !finite(oy) || !finite(angle)) return out;
	const double dx = std::cos(angle), dy = std::sin(angle);
	double bestT = std::numeric_limits<double>::infinity();
	int bestWall = -1;
	for (std::size_t i = 0; i < walls.size(); ++i)
	{
		const Wall& w = walls[i];
		const double t = raykernel::intersect(
			ox, oy, dx, dy, maxRange, raykernel::makeSegment(w.x0, w.y0, w.x1, w.y1));
		if (t != raykernel::kNoHit && betterHit(t, int(i), bestT, bestWall))
		{
			bestT = t;
			bestWall = int(i);
		}
	}
	if (bestWall >= 0)
	{
		out.hit = true;
		out.range = bestT;
		out.wall = bestWall;
		out.cls = walls[std::size_t(bestWall)].cls;
	}
	return out;
}
}  // namespace spf
