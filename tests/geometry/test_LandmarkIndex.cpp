#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "libspf/core/Error.h"
#include "libspf/geometry/LandmarkIndex.h"

TEST_CASE("LandmarkIndex: nearest landmark equals the brute-force search", "[map]")
{
	std::mt19937_64 rng(7);
	std::uniform_real_distribution<double> u(-20, 20);
	std::vector<spf::Landmark> lms;
	for (int i = 0; i < 300; ++i) lms.push_back({u(rng), u(rng), spf::LandmarkClass::Trunk, 0, ""});
	for (double cell : {0.3, 1.0, 2.5})
	{
		const spf::LandmarkIndex index(lms, cell);
		for (int q = 0; q < 5000; ++q)
		{
			const double x = u(rng) * 1.2, y = u(rng) * 1.2, r = 0.1 + std::abs(u(rng)) / 10;
			CHECK(index.nearestSquaredDistance(x, y, r) ==
				  spf::LandmarkIndex::nearestSquaredDistanceBruteForce(lms, x, y, r));
		}
	}
	const spf::LandmarkIndex empty({}, 1.0);
	CHECK(empty.nearestSquaredDistance(0, 0, 0.5) == 0.25);
}

TEST_CASE("LandmarkIndex: nearest landmark of one class", "[map]")
{
	std::mt19937_64 rng(11);
	std::uniform_real_distribution<double> u(-10, 10);
	std::vector<spf::Landmark> lms;
	for (int i = 0; i < 200; ++i)
		lms.push_back({u(rng), u(rng), i % 4 == 0 ? spf::LandmarkClass::Pole : spf::LandmarkClass::Trunk, 0, ""});
	const spf::LandmarkIndex index(lms, 1.0);
	for (int q = 0; q < 3000; ++q)
	{
		const double x = u(rng), y = u(rng), r = 0.2 + std::abs(u(rng)) / 10;
		for (const auto cls : {spf::LandmarkClass::Pole, spf::LandmarkClass::Trunk, spf::LandmarkClass::Background})
			CHECK(index.nearestSquaredDistance(x, y, r, cls) ==
				  spf::LandmarkIndex::nearestSquaredDistanceBruteForce(lms, x, y, r, cls));
	}
	// A trunk right next to the query does not count for a pole query.
	const spf::LandmarkIndex two({{0, 0, spf::LandmarkClass::Trunk, 0, "t"}, {0.3, 0, spf::LandmarkClass::Pole, 0, "p"}});
	CHECK(two.nearestSquaredDistance(0, 0, 0.5) == 0.0);
	CHECK(two.nearestSquaredDistance(0, 0, 0.5, spf::LandmarkClass::Pole) == Approx(0.09));
	CHECK(two.nearestSquaredDistance(0, 0, 0.5, spf::LandmarkClass::Background) == Approx(0.25));
}

// A corrupt map can hold a landmark at x = 1e300 until the map's checks refuse it: the index
// is built with larger cells instead of overflowing its cell indices (UBSan: 1e300 outside
// the range of long), and a query far outside the grid is answered.
TEST_CASE("LandmarkIndex: landmarks and queries far apart stay exact", "[map]")
{
	std::mt19937_64 rng(5);
	std::uniform_real_distribution<double> u(-20, 20);
	std::vector<spf::Landmark> lms;
	for (int i = 0; i < 50; ++i) lms.push_back({u(rng), u(rng), spf::LandmarkClass::Trunk, 0, ""});
	lms.push_back({1e300, 3.0, spf::LandmarkClass::Pole, 0, "far"});
	lms.push_back({-2e5, 1e5, spf::LandmarkClass::Pole, 0, "100 km"});
	const spf::LandmarkIndex index(lms, 1.0);
	for (int q = 0; q < 2000; ++q)
	{
		const double x = u(rng), y = u(rng), r = 0.1 + std::abs(u(rng)) / 10;
		CHECK(index.nearestSquaredDistance(x, y, r) == spf::LandmarkIndex::nearestSquaredDistanceBruteForce(lms, x, y, r));
	}
	for (const double x : {1e300, -1e300, 1e300 + 1e290, -2e5 + 0.5})
	{
		CAPTURE(x);
		const double y = x == -2e5 + 0.5 ? 1e5 : 3.0;
		CHECK(index.nearestSquaredDistance(x, y, 1.0) == spf::LandmarkIndex::nearestSquaredDistanceBruteForce(lms, x, y, 1.0));
		CHECK(index.nearestSquaredDistance(x, -1e300, 1.0) == 1.0);
	}
	CHECK(index.nearestSquaredDistance(1e300, 3.0, 1.0) == 0.0);
	CHECK(std::isnan(index.nearestSquaredDistance(0, 0, std::nan(""))));
	std::vector<spf::Landmark> overflowing = {{-1.7e308, 0, spf::LandmarkClass::Trunk, 0, "a"},
											  {1.7e308, 0, spf::LandmarkClass::Trunk, 0, "b"}};
	CHECK_THROWS_AS(spf::LandmarkIndex(overflowing, 1.0), spf::Error);
}
