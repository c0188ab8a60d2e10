#include <catch2/catch.hpp>

#include "libspf/core/Error.h"
#include "libspf/eval/TrajectoryAssociation.h"

using spf::TumPose;
using namespace spf::eval;

namespace
{
std::vector<TumPose> atStamps(const std::vector<double>& stamps)
{
	std::vector<TumPose> poses;
	for (double t : stamps) poses.push_back(TumPose::planar(t, t, 0, 0));
	return poses;
}
using Idx = std::vector<std::size_t>;
}  // namespace

TEST_CASE("association: pairs within t_max_diff only, nearest stamp", "[eval]")
{
	const auto ref = atStamps({0.0, 1.0, 2.0, 3.0});
	const auto est = atStamps({0.005, 1.02, 2.0});
	const auto a = associate(ref, est);  // default t_max_diff 0.01
	CHECK(a.estimateIsShort);
	CHECK(a.estIndex == Idx{0, 2});
	CHECK(a.refIndex == Idx{0, 2});
	AssociationOptions loose;
	loose.tMaxDiff = 0.05;
	const auto b = associate(ref, est, loose);
	CHECK(b.estIndex == Idx{0, 1, 2});
	CHECK(b.refIndex == Idx{0, 1, 2});
}

TEST_CASE("association: on equal sizes the estimate is the short one", "[eval]")
{
	// Matching from the estimate gives 2 pairs; matching from the reference would give 3
	// (ref 1.004 would take est 1.001 a second time).
	const auto ref = atStamps({0.0, 1.0, 1.004});
	const auto est = atStamps({0.003, 1.001, 5.0});
	const auto a = associate(ref, est);
	CHECK(a.estimateIsShort);
	CHECK(a.estIndex == Idx{0, 1});
	CHECK(a.refIndex == Idx{0, 1});
}

TEST_CASE("association: the shorter reference drives the matching, long poses can repeat", "[eval]")
{
	const auto ref = atStamps({0.0, 1.004});
	const auto est = atStamps({0.003, 1.001, 5.0});
	const auto a = associate(ref, est);
	CHECK_FALSE(a.estimateIsShort);
	CHECK(a.refIndex == Idx{0, 1});
	CHECK(a.estIndex == Idx{0, 1});
	const auto ref2 = atStamps({0.999, 1.004});
	const auto b = associate(ref2, est);
	CHECK(b.refIndex == Idx{0, 1});
	CHECK(b.estIndex == Idx{1, 1});	 // est 1.001 used twice
}

TEST_CASE("association: an exact tie goes to the earlier neighbour", "[eval]")
{
	AssociationOptions o;
	o.tMaxDiff = 0.5;
	// est 0.5 is exactly between ref 0 and ref 1 (all exactly representable).
	const auto a = associate(atStamps({0.0, 1.0, 2.0}), atStamps({0.5, 1.5}), o);
	CHECK(a.estIndex == Idx{0, 1});
	CHECK(a.refIndex == Idx{0, 1});
	// Strictly nearer upper neighbour wins.
	const auto b = associate(atStamps({0.0, 1.0, 2.0}), atStamps({0.625, 1.25}), o);
	CHECK(b.refIndex == Idx{1, 1});
}

TEST_CASE("association: stamps outside the long range are skipped; boundary is inclusive", "[eval]")
{
	AssociationOptions o;
	o.tMaxDiff = 0.25;
	const auto a = associate(atStamps({1.0, 2.0, 3.0, 4.0}), atStamps({0.5, 0.75, 4.25, 4.5}), o);
	CHECK(a.estIndex == Idx{1, 2});	 // 0.75 and 4.25 are exactly max_diff away
	CHECK(a.refIndex == Idx{0, 3});
}

TEST_CASE("association: t_offset shifts the estimate", "[eval]")
{
	AssociationOptions o;
	o.tOffset = -0.5;
	const auto ref = atStamps({0.0, 1.0, 2.0, 3.0});
	const auto a = associate(ref, atStamps({0.5, 1.5, 2.5}), o);
	CHECK(a.estIndex == Idx{0, 1, 2});
	CHECK(a.refIndex == Idx{0, 1, 2});
	// The same offset when the estimate is the long trajectory.
	const auto b = associate(atStamps({1.0, 2.0}), atStamps({0.5, 1.5, 2.5, 3.5}), o);
	CHECK(b.refIndex == Idx{0, 1});
	CHECK(b.estIndex == Idx{1, 2});
	CHECK_THROWS_AS(associate(ref, atStamps({0.5, 1.5, 2.5})), spf::Error);  // no offset: no match
}

TEST_CASE("association: unsorted long stamps use a linear search", "[eval]")
{
	const auto ref = atStamps({3.0, 1.0, 2.0, 0.0});
	const auto a = associate(ref, atStamps({0.0, 2.001}));
	CHECK(a.estIndex == Idx{0, 1});
	CHECK(a.refIndex == Idx{3, 2});
}

TEST_CASE("association: empty trajectories and no overlap are errors", "[eval]")
{
	CHECK_THROWS_AS(associate({}, atStamps({0.0})), spf::Error);
	CHECK_THROWS_AS(associate(atStamps({0.0}), {}), spf::Error);
	CHECK_THROWS_AS(associate(atStamps({0.0, 1.0}), atStamps({10.0, 11.0})), spf::Error);
}
