#include <catch2/catch.hpp>

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/eval/VineyardMetrics.h"

using namespace spf::eval;
using spf::VineyardLayout;
using V = Eigen::Vector2d;

namespace
{
/** Rows along the direction `bearing` [rad], 2.5 m apart, landmarks every metre from 0 to 10 m,
 * given in the order `rowOrder` (to check the layout sorts them). */
spf::MapGeometry makeMap(double bearing = 0.0, std::vector<int> rowOrder = {0, 1, 2})
{
	spf::MapGeometry m;
	const V d(std::cos(bearing), std::sin(bearing)), n(-d.y(), d.x());
	for (int r : rowOrder)
	{
		m.rowNames.push_back("row_" + std::to_string(r));
		for (int k = 0; k <= 10; ++k)
		{
			const V p = k * d + 2.5 * r * n;
			spf::Landmark lm;
			lm.x = p.x();
			lm.y = p.y();
			lm.row = static_cast<int>(m.rowNames.size()) - 1;
			m.landmarks.push_back(lm);
		}
	}
	return m;
}
}  // namespace

TEST_CASE("vineyard layout: rows, corridors, centre lines, headlands", "[eval]")
{
	const VineyardLayout L(makeMap());
	REQUIRE(L.rows().size() == 3);
	CHECK(L.corridorCount() == 4);
	CHECK(L.corridor(V(5, -1)) == 0);
	CHECK(L.corridor(V(5, 1.25)) == 1);
	CHECK(L.corridor(V(5, 3.75)) == 2);
	CHECK(L.corridor(V(5, 6)) == 3);
	CHECK(L.corridor(V(5, 2.5)) == 2);	// on row 1's line: the corridor after it
	CHECK(L.nearestRow(V(5, 1.0)) == 0);
	CHECK(L.nearestRow(V(5, 1.5)) == 1);
	CHECK(L.signedOffset(1, V(3, 3.0)) == Approx(0.5));
	CHECK(L.centreLineOffset(1, V(5, 1.25)) == Approx(0.0).margin(1e-12));
	CHECK(L.centreLineOffset(1, V(5, 1.75)) == Approx(0.5));
	CHECK(L.centreLineOffset(0, V(5, -1.0)) == Approx(0.25));	// outer centre line at y = -1.25
	CHECK(L.centreLineOffset(3, V(5, 6.0)) == Approx(-0.25));	// outer centre line at y = 6.25
	CHECK_FALSE(L.beyondRowEnds(1, V(5, 1.25)));
	CHECK_FALSE(L.beyondRowEnds(1, V(10, 1.25)));
	CHECK(L.beyondRowEnds(1, V(11, 1.25)));
	CHECK(L.beyondRowEnds(1, V(-0.5, 1.25)));
	CHECK_FALSE(L.beyondRowEnds(1, V(-0.5, 1.25), 1.0));
	CHECK_THROWS_AS(L.centreLineOffset(4, V(0, 0)), spf::Error);
}

TEST_CASE("vineyard layout: any bearing, rows given in any order", "[eval]")
{
	const double b = 0.6;
	const VineyardLayout L(makeMap(b, {2, 0, 1}));
	const V d(std::cos(b), std::sin(b)), n(-d.y(), d.x());
	CHECK(L.rows()[0].row == 1);  // map row index 1 holds geometric row 0
	CHECK(L.corridor(5 * d + 1.25 * n) == 1);
	CHECK(L.corridor(5 * d + 3.75 * n) == 2);
	CHECK(L.centreLineOffset(2, 5 * d + 3.5 * n) == Approx(-0.25));
	CHECK(L.beyondRowEnds(2, 12 * d + 3.75 * n));
}

TEST_CASE("vineyard layout: too few rows or landmarks are errors", "[eval]")
{
	spf::MapGeometry one = makeMap(0, {0});
	CHECK_THROWS_AS(VineyardLayout(one), spf::Error);
	spf::MapGeometry m = makeMap();
	spf::Landmark lone;
	lone.row = 3;
	m.rowNames.push_back("row_lonely");
	m.landmarks.push_back(lone);
	try
	{
		VineyardLayout bad(m);
		FAIL("expected an error");
	}
	catch (const spf::Error& e)
	{
		CHECK(std::string(e.what()).find("row_lonely") != std::string::npos);
	}
}

TEST_CASE("vineyard metrics: a perfect estimate in mid-corridor", "[eval]")
{
	const VineyardLayout L(makeMap());
	std::vector<V> gt;
	for (int k = 0; k <= 10; ++k) gt.push_back(V(k, 1.25));
	const auto m = computeVineyardMetrics(L, gt, gt);
	CHECK(m.poses == 11);
	CHECK(m.inRowPoses == 11);
	CHECK(m.headlandPoses == 0);
	CHECK(m.rowCorrectFraction == 1.0);
	// The published cross-track: half the row spacing for a perfect estimate.
	CHECK(m.crossTrackToRowLine.mean == Approx(1.25));
	CHECK(m.corridorCorrectFraction == 1.0);
	CHECK(m.crossTrackError.max == Approx(0.0).margin(1e-12));
	CHECK(m.estimateToCentreLine.max == Approx(0.0).margin(1e-12));
	CHECK(m.wrongCorridorEpisodes == 0);
	CHECK(m.wrongCorridorLength == 0.0);
}

TEST_CASE("vineyard metrics: wrong-corridor episodes, lateral error, headland split", "[eval]")
{
	const VineyardLayout L(makeMap());
	// GT: down corridor 1 at y = 1.0 (x = 0..10), then 3 headland poses at x = 11, 12, 13.
	std::vector<V> gt, est;
	for (int k = 0; k <= 10; ++k) gt.push_back(V(k, 1.0));
	for (int k = 11; k <= 13; ++k) gt.push_back(V(k, 1.0));
	est = gt;
	// Estimate 0.3 m to the left everywhere; in corridor 2 (y = 3.5) at x = 2, 3 and at x = 7;
	// and wrong in the headland too (not counted as a corridor error).
	for (auto& p : est) p.y() += 0.3;
	est[2].y() = est[3].y() = est[7].y() = 3.5;
	est[12].y() = 6.0;
	const auto m = computeVineyardMetrics(L, gt, est);
	CHECK(m.poses == 14);
	CHECK(m.inRowPoses == 11);
	CHECK(m.headlandPoses == 3);
	CHECK(m.corridorCorrectFraction == Approx(8.0 / 11.0));
	CHECK(m.wrongCorridorPoses == 3);
	CHECK(m.wrongCorridorEpisodes == 2);
	CHECK(m.wrongCorridorLength == Approx(3.0));  // (0.5 + 1 + 0.5) + (0.5 + 0.5), 1 m spacing
	// Lateral error: 0.3 on 8 poses, 2.5 on 3 poses.
	CHECK(m.crossTrackError.max == Approx(2.5));
	CHECK(m.crossTrackError.median == Approx(0.3));
	CHECK(m.crossTrackError.mean == Approx((8 * 0.3 + 3 * 2.5) / 11));
	// Estimate 0.3 m left of GT at y = 1.0: 0.05 from the centre line y = 1.25.
	CHECK(m.estimateToCentreLine.min == Approx(0.05));
	REQUIRE(m.apeHeadland);
	CHECK(m.apeHeadland->count == 3);
	CHECK(m.apeHeadland->max == Approx(5.0));
	REQUIRE(m.apeInRows);
	CHECK(m.apeInRows->count == 11);
	// Published metrics over all 14 poses: GT nearest row 0 (y = 1.0); the estimate at y = 1.3 is
	// nearest to row 1 -> "row wrong" although it is in the right corridor.
	CHECK(m.rowCorrectFraction == Approx(0.0));
	CHECK(m.crossTrackToRowLine.min == Approx(1.3));
	CHECK(m.gtCorridor[0] == 1);
	CHECK(m.estCorridor[2] == 2);
	CHECK(m.headland[12]);
	CHECK_THROWS_AS(computeVineyardMetrics(L, gt, {V(0, 0)}), spf::Error);
}
