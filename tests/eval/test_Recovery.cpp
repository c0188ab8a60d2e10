#include <catch2/catch.hpp>

#include "libspf/core/Error.h"
#include "libspf/eval/Recovery.h"

using spf::eval::measureRecovery;
using spf::eval::RecoveryOptions;

namespace
{
// A straight drive at 1 m/s along x, one pose per second; the estimate is off by `err(t)` across.
struct Track
{
	std::vector<double> t;
	std::vector<Eigen::Vector2d> gt, est;
};
template <typename F>
Track track(int n, F err)
{
	Track k;
	for (int i = 0; i < n; ++i)
	{
		k.t.push_back(100.0 + i);
		k.gt.emplace_back(i, 0);
		k.est.emplace_back(i, err(i));
	}
	return k;
}
}  // namespace

TEST_CASE("Recovery: distance from the start to the first stretch within tolerance", "[eval]")
{
	// 2.5 m off until t = 110, 1 m at 110-111, within 0.3 m from 112 on.
	const auto k = track(30, [](int i) { return i < 10 ? 2.5 : i < 12 ? 1.0 : 0.3; });
	RecoveryOptions o;
	o.fromS = 105;
	const auto r = measureRecovery(k.t, k.gt, k.est, {}, o);
	CHECK(r.startIndex == 5);
	REQUIRE(r.recoveredIndex);
	CHECK(*r.recoveredIndex == 12);
	CHECK(*r.distance == Approx(7.0));
	CHECK(*r.time == Approx(7.0));
	CHECK(r.pathAfterStart == Approx(24.0));
}

TEST_CASE("Recovery: a brief pass within tolerance does not count; corridor flags do", "[eval]")
{
	// Within tolerance only at t = 103 (one pose), then from 110 on.
	const auto k = track(20, [](int i) { return i == 3 || i >= 10 ? 0.1 : 2.0; });
	RecoveryOptions o;
	o.fromS = 100;
	o.holdS = 3;
	auto r = measureRecovery(k.t, k.gt, k.est, {}, o);
	REQUIRE(r.recoveredIndex);
	CHECK(*r.recoveredIndex == 10);
	// The estimate in another corridor at 110-114 although close: recovered at 115.
	std::vector<bool> corridor(20, true);
	for (int i = 10; i < 15; ++i) corridor[i] = false;
	r = measureRecovery(k.t, k.gt, k.est, corridor, o);
	REQUIRE(r.recoveredIndex);
	CHECK(*r.recoveredIndex == 15);
	CHECK(*r.distance == Approx(15.0));
}

TEST_CASE("Recovery: never recovered, bad inputs", "[eval]")
{
	const auto k = track(10, [](int) { return 1.0; });
	RecoveryOptions o;
	o.fromS = 102;
	const auto r = measureRecovery(k.t, k.gt, k.est, {}, o);
	CHECK_FALSE(r.recoveredIndex);
	CHECK_FALSE(r.distance);
	CHECK(r.pathAfterStart == Approx(7.0));
	o.fromS = 200;
	CHECK_THROWS_AS(measureRecovery(k.t, k.gt, k.est, {}, o), spf::Error);
	o.fromS = 0;
	CHECK_THROWS_AS(measureRecovery(k.t, k.gt, {}, {}, o), spf::Error);
	CHECK_THROWS_AS(measureRecovery({}, {}, {}, {}, o), spf::Error);
}

TEST_CASE("Recovery: a teleport of the ground truth (kidnap) is not travel", "[eval]")
{
	// 1 m/s, with a 20 m jump between t = 104 and 105; recovered at t = 108.
	auto k = track(20, [](int i) { return i < 8 ? 3.0 : 0.0; });
	for (int i = 5; i < 20; ++i)
	{
		k.gt[i].x() += 20;
		k.est[i].x() += 20;
	}
	RecoveryOptions o;
	o.fromS = 100;
	const auto r = measureRecovery(k.t, k.gt, k.est, {}, o);
	REQUIRE(r.distance);
	CHECK(*r.distance == Approx(7.0));	// 8 steps of 1 m, one of them the jump
}
