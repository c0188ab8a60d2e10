#include <catch2/catch.hpp>

#include "libspf/localization/OdometryTracker.h"

TEST_CASE("Odometry increments are in the previous robot frame, reversing included", "[localization]")
{
	spf::OdometryTracker tracker;
	CHECK_FALSE(tracker.update(mrpt::poses::CPose2D(1, 1, M_PI / 2)).has_value());
	// Forward 0.5 m while facing +y.
	auto inc = tracker.update(mrpt::poses::CPose2D(1, 1.5, M_PI / 2));
	REQUIRE(inc.has_value());
	CHECK(inc->x() == Approx(0.5));
	CHECK(inc->y() == Approx(0.0).margin(1e-12));
	CHECK(inc->phi() == Approx(0.0).margin(1e-12));
	// Backwards 0.2 m.
	inc = tracker.update(mrpt::poses::CPose2D(1, 1.3, M_PI / 2));
	CHECK(inc->x() == Approx(-0.2));
}

TEST_CASE("Odometry scale multiplies the translation, not the rotation", "[localization]")
{
	spf::OdometryTracker tracker(0.95);
	tracker.update(mrpt::poses::CPose2D(0, 0, 0));
	// 1 m forward and 0.2 m left while turning 0.3 rad.
	const auto inc = tracker.update(mrpt::poses::CPose2D(1.0, 0.2, 0.3));
	REQUIRE(inc.has_value());
	CHECK(inc->x() == Approx(0.95));
	CHECK(inc->y() == Approx(0.19));
	CHECK(inc->phi() == Approx(0.3));
}
