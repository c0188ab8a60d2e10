#include <catch2/catch.hpp>

#include <random>

#include "libspf/map/LandmarkIndex.h"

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
