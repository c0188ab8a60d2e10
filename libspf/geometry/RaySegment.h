#pragma once
// The one ray-segment intersection kernel of the library. WallIndex and the brute-force
// reference both call it on the same precomputed numbers, so "identical to brute force"
// means bit-identical ranges and the same wall, not merely close.
//
// Ray: o + t*d, d a unit vector, 0 <= t <= maxRange.  Segment: p + s*e, 0 <= s <= 1.
// Conventions (documented in docs/likelihood.md):
//  - an endpoint counts as part of the segment, with a relative tolerance kEndpointTol on s,
//    so a ray through the shared vertex of two consecutive walls never slips between them;
//  - a ray whose origin lies on a segment hits it at range 0 (whatever its direction);
//  - a ray parallel to a segment (|sin| <= kParallelTol) hits it only when collinear
//    (origin within kCollinearTol of the segment's line), at the first point of overlap.

#include <algorithm>
#include <cmath>
#include <limits>

namespace spf::raykernel
{
constexpr double kEndpointTol = 1e-9;  //!< on s (fraction of the segment's length)
constexpr double kParallelTol = 1e-12;	//!< on |sin(angle between ray and segment)|
constexpr double kCollinearTol = 1e-9;	//!< [m] distance of the origin to the segment line
constexpr double kOriginTol = 1e-12;  //!< [m] t in [-kOriginTol, 0) counts as a hit at 0

/** What intersect() returns for no contact: larger than any range, so that the nearest
 * hit is a plain minimum. */
constexpr double kNoHit = std::numeric_limits<double>::infinity();

/** Precomputed form of one segment. */
struct Segment
{
	double px, py;	//!< start point
	double ex, ey;	//!< end - start
	double parEps;	//!< kParallelTol * |e|: threshold on cross(d, e) for "parallel"
};

inline Segment makeSegment(double x0, double y0, double x1, double y1)
{
	const double ex = x1 - x0, ey = y1 - y0;
	return {x0, y0, ex, ey, kParallelTol * std::sqrt(ex * ex + ey * ey)};
}

/** The parallel case of intersect(): only a collinear segment can be touched, first at
 * the nearer of its endpoints (or at the origin, if the origin lies on it). */
inline double intersectParallel(
	double dx, double dy, double maxRange, double rx, double ry, double ex, double ey, double numS)
{
	// numS = cross(p - o, d) is the signed distance of p to the ray's line (d is a unit vector).
	if (std::abs(numS) > kCollinearTol) return kNoHit;
	const double t0 = rx * dx + ry * dy;  // projections of both endpoints on the ray
	const double t1 = t0 + ex * dx + ey * dy;
	const double lo = t0 < t1 ? t0 : t1, hi = t0 < t1 ? t1 : t0;
	if (hi < -kOriginTol) return kNoHit;
	const double t = lo > 0.0 ? lo : 0.0;
	return t <= maxRange ? t : kNoHit;
}

/** Range along the ray to its first contact with the segment, or kNoHit (+infinity) if
 * there is none within [0, maxRange]. */
inline double intersect(
	double ox, double oy, double dx, double dy, double maxRange, double px, double py, double ex,
	double ey, double parEps)
{
	const double rx = px - ox, ry = py - oy;  // p - o
	const double den = dx * ey - dy * ex;  // cross(d, e)
	const double numS = rx * dy - ry * dx;	// cross(p - o, d)
	const double aden = std::abs(den);
	if (__builtin_expect(aden <= parEps, 0))
		return intersectParallel(dx, dy, maxRange, rx, ry, ex, ey, numS);
	// s = numS / den and t = numT / den, tested as s * |den| and t * |den|: most walls of
	// a cell are rejected, and only a hit needs the division.
	const double sgn = std::copysign(1.0, den);
	const double ns = numS * sgn;
	if (!(ns >= -kEndpointTol * aden && ns <= (1.0 + kEndpointTol) * aden)) return kNoHit;
	const double nt = (rx * ey - ry * ex) * sgn;  // cross(p - o, e) * sign(den)
	if (nt < 0.0) return nt >= -kOriginTol * aden ? 0.0 : kNoHit;	// [-tol, 0) counts as 0
	const double t = nt / aden;
	return t <= maxRange ? t : kNoHit;
}

inline double intersect(
	double ox, double oy, double dx, double dy, double maxRange, const Segment& g)
{
	return intersect(ox, oy, dx, dy, maxRange, g.px, g.py, g.ex, g.ey, g.parEps);
}
}  // namespace spf::raykernel
