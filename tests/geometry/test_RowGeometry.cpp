#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "libspf/geometry/RowGeometry.h"

using namespace spf::rows;

namespace
{
/** Points along a circular arc of radius R (sagitta ~ L²/8R), chord at `bearingDeg` (CW
 * from north), arc length L, evenly spaced; returned with their arc parameter. */
std::vector<std::pair<P2, double>> arcRow(double bearingDeg, double L, double R, int n, P2 start)
{
	const double b = bearingDeg * M_PI / 180.0;
	const P2 d{std::sin(b), std::cos(b)}, nrm{std::cos(b), -std::sin(b)};
	std::vector<std::pair<P2, double>> out;
	for (int i = 0; i < n; ++i)
	{
		const double s = L * i / (n - 1);
		const double phi = (s - L / 2) / R;
		const double u = R * std::sin(phi), v = R * (1 - std::cos(phi));
		out.push_back({{start.x + u * d.x + v * nrm.x, start.y + u * d.y + v * nrm.y}, s});
	}
	return out;
}
}  // namespace

TEST_CASE("RowGeometry: principal axis at any bearing", "[map][rows]")
{
	for (double bearing : {0.0, 37.0, 90.0, 113.0, 171.5})
	{
		const auto row = arcRow(bearing, 30, 1e9, 20, {5, -3});
		std::vector<P2> pts;
		for (const auto& [p, s] : row) pts.push_back(p);
		const Axis a = principalAxis(pts);
		const double b = bearing * M_PI / 180.0;
		// The axis is parallel to the row (either sign).
		CHECK(std::abs(a.dir.x * std::sin(b) + a.dir.y * std::cos(b)) == Approx(1.0).margin(1e-9));
		CHECK(a.centre.x == Approx(5.0).margin(1e-6));	// the row is centred on its start point
		CHECK(a.centre.y == Approx(-3.0).margin(1e-6));
	}
}

TEST_CASE("RowGeometry: a shuffled curved row at an arbitrary bearing is ordered along the arc", "[map][rows]")
{
	// 60 m arc of radius 150 m (sagitta 3 m) at bearing 113 degrees.
	auto row = arcRow(113.0, 60, 150, 41, {-20, 40});
	std::mt19937_64 rng(7);
	std::shuffle(row.begin(), row.end(), rng);
	std::vector<P2> pts;
	for (const auto& [p, s] : row) pts.push_back(p);
	const auto order = orderAlongAxis(pts, principalAxis(pts));
	REQUIRE(order.size() == row.size());
	const bool increasing = row[order.front()].second < row[order.back()].second;
	for (std::size_t i = 0; i + 1 < order.size(); ++i)
	{
		const double s0 = row[order[i]].second, s1 = row[order[i + 1]].second;
		CHECK((increasing ? s1 - s0 : s0 - s1) == Approx(1.5).margin(1e-9));  // neighbours on the arc
	}
	// Its sagitta is 3 m, yet a quadratic row line sees no outlier at 0.1 m...
	CHECK(offRowPoints(pts, 0.10).empty());
	// ...and a trunk pushed 0.8 m sideways is found, with its distance.
	auto bent = pts;
	bent[5].x += 0.8 * std::cos(113.0 * M_PI / 180.0);
	bent[5].y -= 0.8 * std::sin(113.0 * M_PI / 180.0);
	const auto off = offRowPoints(bent, 0.3);
	REQUIRE(off.size() == 1);
	CHECK(off[0].index == 5);
	CHECK(off[0].distance == Approx(0.8).margin(0.05));
}

TEST_CASE("RowGeometry: polyline parameter and distance", "[map][rows]")
{
	const std::vector<P2> line{{0, 0}, {10, 0}, {10, 5}};
	CHECK(arcParameter({3, 1}, line) == Approx(3));
	CHECK(arcParameter({11, 4}, line) == Approx(14));
	CHECK(distanceToPolyline({3, 1}, line) == Approx(1));
	CHECK(distanceToPolyline({12, 7}, line) == Approx(std::hypot(2, 2)));
}

TEST_CASE("RowGeometry: trunks within a post-to-post span", "[map][rows]")
{
	// 6 m span, 1.4 m spacing, 0.6 m clearance: floor(4.8/1.4)+1 = 4 trunks centred on 3 m.
	const auto a = trunkOffsetsInSpan(6.0, 1.4, 0.6);
	REQUIRE(a.size() == 4);
	CHECK(a[0] == Approx(0.9));
	CHECK(a[1] == Approx(2.3));
	CHECK(a[2] == Approx(3.7));
	CHECK(a[3] == Approx(5.1));
	// Exactly 2·clearance + 4·spacing: the 5th trunk is not lost to rounding.
	const auto b = trunkOffsetsInSpan(6.0, 1.2, 0.6);
	REQUIRE(b.size() == 5);
	CHECK(b.front() == Approx(0.6));
	CHECK(b.back() == Approx(5.4));
	// A 1 m end segment has no room for a trunk 0.6 m from both posts.
	CHECK(trunkOffsetsInSpan(1.0, 1.4, 0.6).empty());
	// Exactly 2·clearance: one trunk in the middle.
	const auto c = trunkOffsetsInSpan(1.2, 1.4, 0.6);
	REQUIRE(c.size() == 1);
	CHECK(c[0] == Approx(0.6));
}

TEST_CASE("RowGeometry: natural order of row names", "[map][rows]")
{
	std::vector<std::string> names{"row_10", "row_2", "row_1", "row_02", "R3", "row_1a", "row_9"};
	std::sort(names.begin(), names.end(), naturalLess);
	CHECK(names == std::vector<std::string>{"R3", "row_1", "row_1a", "row_02", "row_2", "row_9", "row_10"});
	CHECK_FALSE(naturalLess("row_2", "row_2"));
}
