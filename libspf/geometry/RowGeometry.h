#pragma once
// Plane geometry of vineyard rows in the local frame: principal axis, ordering along a row,
// distance from a row's line, trunk placement within a post-to-post span, natural ordering
// of row names. Pure functions, no survey or file knowledge.

#include <cstddef>
#include <string>
#include <vector>

namespace spf::rows
{
struct P2
{
	double x = 0, y = 0;
};

/** A row's principal axis: the centroid and the unit direction of largest spread (PCA of
 * the points). For a single point the direction is +x. */
struct Axis
{
	P2 centre;
	P2 dir{1, 0};
	double along(const P2& p) const { return (p.x - centre.x) * dir.x + (p.y - centre.y) * dir.y; }
	double across(const P2& p) const { return -(p.x - centre.x) * dir.y + (p.y - centre.y) * dir.x; }
};
Axis principalAxis(const std::vector<P2>& pts);

/** Indices of `pts` sorted by their projection on the axis (stable: equal projections keep
 * their input order). Exact for straight rows at any bearing, and for curved rows as long as
 * the row does not turn by more than 90 degrees away from its chord. */
std::vector<std::size_t> orderAlongAxis(const std::vector<P2>& pts, const Axis& axis);

/** Arc-length parameter of the point of `line` closest to `p` (0 at the first vertex). */
double arcParameter(const P2& p, const std::vector<P2>& line);
/** Distance from `p` to the polyline. */
double distanceToPolyline(const P2& p, const std::vector<P2>& line);

/** Landmarks off the row's line. The row line is the least-squares curve
 * across = a + b·along + c·along² in the principal-axis frame of the points (a straight line
 * when fewer than 5 points define it; no check for rows of fewer than 3). Repeatedly, the
 * point farthest from the fit through all remaining points is measured against the fit
 * through the others; if farther than `maxDistance` it is rejected and the loop goes on.
 * Returns {index, distance} of the rejected points. The quadratic follows slightly curved
 * rows, so that their bend is not taken for outliers. */
struct OffRow
{
	std::size_t index;
	double distance;
};
std::vector<OffRow> offRowPoints(const std::vector<P2>& pts, double maxDistance);

/** Positions (distance from the span's first post) of the trunks in a post-to-post span of
 * length `span`: `spacing` apart, centred in the span, none closer than `clearance` to
 * either post: n = floor((span − 2·clearance)/spacing) + 1 trunks (0 if the span is shorter
 * than 2·clearance), at span/2 + (k − (n−1)/2)·spacing, k = 0..n−1. */
std::vector<double> trunkOffsetsInSpan(double span, double spacing, double clearance);

/** "Natural" order: digit runs compare as numbers ("row_2" < "row_10"); ties broken by
 * plain string order so that the order is total. */
bool naturalLess(const std::string& a, const std::string& b);

}  // namespace spf::rows
