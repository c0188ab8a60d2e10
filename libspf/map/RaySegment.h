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

#include <cmath>

namespace spf::raykernel
{
constexpr double kEndpointTol = 1e-9;  //!< on s (fraction of the segment's length)
constexpr double kParallelTol = 1e-12;	//!< on |sin(angle between ray and segment)|
constexpr double kCollinearTol = 1e-9;	//!< [m] distance of the origin to the segment line
constexpr double kOriginTol = 1e-12;  //!< [m] t in [-kOriginTol, 0) counts as a hit at 0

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

/** Range along the ray to its first contact with the segment, or a negative value if
 * there is none within [0, maxRange]. */
inline double intersect(
	double ox, double oy, double dx, double dy, double maxRange, double px, double py, double ex,
	double ey, double parEps)
{
	const double rx = px - ox, ry = py - oy;  // p - o
	const double den = dx * ey - dy * ex;  // cross(d, e)
	const double numS = rx * dy - ry * dx;	// cross(p - o, d)
	if (std::abs(den) > parEps)
	{
		const double inv = 1.0 / den;
		const double s = numS * inv;
		if (!(s >= -kEndpointTol && s <= 1.0 + kEndpointTol)) return -1.0;
		double t = (rx * ey - ry * ex) * inv;  // cross(p - o, e) / cross(d, e)
		if (t < 0.0)
		{
			if (t < -kOriginTol) return -1.0;
			t = 0.0;
		}
		return t <= maxRange ? t : -1.0;
	}
	// Parallel: only a collinear segment can be touched. numS = cross(p - o, d) is the
	// signed distance of p to the ray's line (d is a unit vector).
	if (std::abs(numS) > kCollinearTol) return -1.0;
	const double t0 = rx * dx + ry * dy;  // projections of both endpoints on the ray
	const double t1 = t0 + ex * dx + ey * dy;
	const double lo = t0 < t1 ? t0 : t1, hi = t0 < t1 ? t1 : t0;
	if (hi < -kOriginTol) return -1.0;
	const double t = lo > 0.0 ? lo : 0.0;
	return t <= maxRange ? t : -1.0;
}

inline double intersect(
	double ox, double oy, double dx, double dy, double maxRange, const Segment& g)
{
	return intersect(ox, oy, dx, dy, maxRange, g.px, g.py, g.ex, g.ey, g.parEps);
}
}  // namespace spf::raykernel
