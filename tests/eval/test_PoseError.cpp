#include <catch2/catch.hpp>

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/eval/ErrorStatistics.h"
#include "libspf/eval/PoseError.h"
#include "libspf/eval/TrajectoryEvaluation.h"

using spf::TumPose;
using namespace spf::eval;

namespace
{
std::vector<Pose3> planarPoses(const std::vector<std::array<double, 3>>& xyYaw)
{
	std::vector<Pose3> out;
	for (const auto& p : xyYaw) out.push_back(toPose(TumPose::planar(0, p[0], p[1], p[2])));
	return out;
}
}  // namespace

TEST_CASE("statistics: hand-computed values, population std, even-count median", "[eval]")
{
	const auto s = computeStatistics({1.0, 0.0, 3.0});
	CHECK(s.count == 3);
	CHECK(s.rmse == Approx(std::sqrt(10.0 / 3.0)));
	CHECK(s.mean == Approx(4.0 / 3.0));
	CHECK(s.median == 1.0);
	CHECK(s.std == Approx(std::sqrt(14.0 / 9.0)));	// divisor n, not n - 1
	CHECK(s.min == 0.0);
	CHECK(s.max == 3.0);
	CHECK(s.sse == Approx(10.0));
	CHECK(computeStatistics({4.0, 1.0, 3.0, 2.0}).median == 2.5);
	CHECK_THROWS_AS(computeStatistics({}), spf::Error);
}

TEST_CASE("APE: translation errors of hand-made poses", "[eval]")
{
	const auto ref = planarPoses({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
	const auto est = planarPoses({{0, 1, 0.3}, {1, 0, 2.0}, {2, -3, -1.0}});
	const auto e = apeTranslation(ref, est);
	REQUIRE(e.size() == 3);
	CHECK(e[0] == Approx(1.0));
	CHECK(e[1] == Approx(0.0).margin(1e-15));
	CHECK(e[2] == Approx(3.0));
	const auto r = apeRotationDeg(ref, est);
	CHECK(r[0] == Approx(0.3 * 180 / M_PI));
	CHECK(r[1] == Approx(2.0 * 180 / M_PI));
	CHECK_THROWS_AS(apeTranslation(ref, planarPoses({{0, 0, 0}})), spf::Error);
}

TEST_CASE("RPE pairs: frames and metres, chosen on the estimate", "[eval]")
{
	const auto five = planarPoses({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}});
	CHECK(rpePairs(five, 2, DeltaUnit::Frames) == IndexPairs{{0, 2}, {2, 4}});
	CHECK(rpePairs(five, 3, DeltaUnit::Frames) == IndexPairs{{0, 3}});
	CHECK(rpePairs(five, 1, DeltaUnit::Frames).size() == 4);
	// Accumulated 0.4, 0.8, 1.5 -> index 3 (reset), then 0.1, 1.2 -> index 5.
	const auto path = planarPoses({{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}, {1.5, 0, 0}, {1.6, 0, 0}, {2.7, 0, 0}});
	CHECK(rpePairs(path, 1.0, DeltaUnit::Meters) == IndexPairs{{0, 3}, {3, 5}});
	// 0.4, 0.8 -> index 2; 0.7, 0.8 -> index 4; 1.1 -> index 5.
	CHECK(rpePairs(path, 0.75, DeltaUnit::Meters) == IndexPairs{{0, 2}, {2, 4}, {4, 5}});
	CHECK_THROWS_AS(rpePairs(five, 1.5, DeltaUnit::Frames), spf::Error);
	CHECK_THROWS_AS(rpePairs(five, 5, DeltaUnit::Frames), spf::Error);
	CHECK_THROWS_AS(rpePairs(path, 10.0, DeltaUnit::Meters), spf::Error);
	CHECK_THROWS_AS(rpePairs(path, 0.0, DeltaUnit::Meters), spf::Error);
}

TEST_CASE("RPE: a rotation-only error and the identity-heading pitfall", "[eval]")
{
	// Same positions, the estimate turned by 90 degrees: relative motion (1,0) in the
	// reference becomes (0,-1) in the estimate's own frame, error (-1,-1): sqrt(2) =
	// 2 sin(45 deg) * 1 m. The world-frame RPE sees no error.
	const auto ref = planarPoses({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
	const auto est = planarPoses({{0, 0, M_PI / 2}, {1, 0, M_PI / 2}, {2, 0, M_PI / 2}});
	const auto pairs = rpePairs(est, 1, DeltaUnit::Frames);
	for (double e : rpeTranslation(ref, est, pairs)) CHECK(e == Approx(std::sqrt(2.0)));
	for (double e : rpeRotationDeg(ref, est, pairs)) CHECK(e == Approx(0.0).margin(1e-12));
	for (double e : rpeTranslationWorld(ref, est, pairs)) CHECK(e == Approx(0.0).margin(1e-12));

	// Turning in place: no translation error, 30 degrees of rotation error.
	const auto still = planarPoses({{0, 0, 0}, {0, 0, 0}});
	const auto turning = planarPoses({{0, 0, 0}, {0, 0, M_PI / 6}});
	const IndexPairs one{{0, 1}};
	CHECK(rpeTranslation(still, turning, one)[0] == Approx(0.0).margin(1e-12));
	CHECK(rpeRotationDeg(still, turning, one)[0] == Approx(30.0));
}

TEST_CASE("RPE: a stretched estimate", "[eval]")
{
	// Estimate moves 1.5 m per step where the reference moves 1 m, same heading: 0.5 m each.
	const auto ref = planarPoses({{0, 0, 0.4}, {std::cos(0.4), std::sin(0.4), 0.4}});
	const auto est = planarPoses({{5, 5, 0.4}, {5 + 1.5 * std::cos(0.4), 5 + 1.5 * std::sin(0.4), 0.4}});
	CHECK(rpeTranslation(ref, est, {{0, 1}})[0] == Approx(0.5));
	CHECK(rpeTranslationWorld(ref, est, {{0, 1}})[0] == Approx(0.5));
}

TEST_CASE("evaluation: associate, align (SE(3), Sim(3), scale only, SE(2)) and compute", "[eval]")
{
	// Reference: an L-shaped path; estimate: the same path rotated by 0.5 rad, shifted, with
	// shifted stamps (within t_max_diff) and one extra pose.
	std::vector<TumPose> ref, est;
	const std::vector<std::array<double, 2>> xy{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}};
	const double a = 0.5, tx = 10, ty = -4;
	for (std::size_t i = 0; i < xy.size(); ++i)
	{
		const double x = xy[i][0], y = xy[i][1];
		ref.push_back(TumPose::planar(i, x, y, 0.0));
		est.push_back(TumPose::planar(
			i + 0.004, std::cos(a) * x - std::sin(a) * y + tx, std::sin(a) * x + std::cos(a) * y + ty, a));
	}
	est.push_back(TumPose::planar(100, 0, 0, 0));

	EvaluationOptions raw;
	const auto r = evaluateTrajectories(ref, est, raw);
	CHECK_FALSE(r.association.estimateIsShort);
	CHECK(r.association.size() == 6);
	CHECK(r.apeTranslation.rmse > 5);
	CHECK_FALSE(r.alignment.has_value());
	// RPE is invariant to a rigid motion of the whole estimate.
	CHECK(r.rpeTranslation.max == Approx(0.0).margin(1e-9));
	CHECK(r.rpeTranslationWorld.max > 0.2);

	for (bool planar : {false, true})
	{
		EvaluationOptions o;
		o.align = true;
		o.planar = planar;
		const auto al = evaluateTrajectories(ref, est, o);
		CHECK(al.apeTranslation.rmse == Approx(0.0).margin(1e-9));
		CHECK(al.apeRotationDeg.max == Approx(0.0).margin(1e-6));
		CHECK(al.rpeTranslationWorld.max == Approx(0.0).margin(1e-9));
		REQUIRE(al.alignment);
		CHECK(std::atan2(al.alignment->R(1, 0), al.alignment->R(0, 0)) == Approx(-a));
	}

	// Scale: the estimate at twice the size, Sim(3) recovers it, scale-only halves it.
	std::vector<TumPose> big = ref;
	for (auto& p : big)
	{
		p.x = 2 * p.x + 1;
		p.y = 2 * p.y;
	}
	EvaluationOptions sim;
	sim.align = sim.correctScale = true;
	const auto s = evaluateTrajectories(ref, big, sim);
	CHECK(s.alignment->scale == Approx(0.5));
	CHECK(s.apeTranslation.rmse == Approx(0.0).margin(1e-9));
	EvaluationOptions scaleOnly;
	scaleOnly.correctScale = true;
	const auto so = evaluateTrajectories(ref, big, scaleOnly);
	CHECK(so.alignment->scale == Approx(0.5));
	CHECK((so.alignment->R - Eigen::Matrix3d::Identity()).norm() == 0.0);
	// Scaled about the origin: every point ends up (0.5, 0) away from the reference.
	CHECK(so.apeTranslation.max == Approx(0.5));
	CHECK(so.apeTranslation.min == Approx(0.5));
}

TEST_CASE("evaluation: planar mode ignores altitude and tilt", "[eval]")
{
	std::vector<TumPose> ref, est;
	for (int i = 0; i < 4; ++i)
	{
		ref.push_back(TumPose::planar(i, i, 0, 0));
		TumPose p = TumPose::planar(i, i, 0.5, 0);
		p.z = 3.0 * i;	// altitude error
		est.push_back(p);
	}
	EvaluationOptions o;
	CHECK(evaluateTrajectories(ref, est, o).apeTranslation.max > 3);
	o.planar = true;
	const auto r = evaluateTrajectories(ref, est, o);
	CHECK(r.apeTranslation.max == Approx(0.5));
	CHECK(r.apeTranslation.min == Approx(0.5));
}
