#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "libspf/sim/CylinderCaster.h"

using namespace spf::sim;

TEST_CASE("CylinderCaster: range to a known circle is exact", "[sim]")
{
	const CylinderCaster caster({{5.0, 0.0, 0.05, 7}});
	const CircleHit h = caster.cast(0, 0, 1, 0, 50);
	REQUIRE(h.hit);
	CHECK(h.id == 7);
	CHECK(h.range == Approx(4.95).margin(1e-12));
	// Tangent-ish ray through y = 0.04: entry at x = 5 - sqrt(0.05^2 - 0.04^2) = 4.97.
	const CircleHit h2 = caster.cast(0, 0.04, 1, 0, 50);
	REQUIRE(h2.hit);
	CHECK(h2.range == Approx(4.97).margin(1e-12));
	CHECK_FALSE(caster.cast(0, 0.06, 1, 0, 50).hit);  // passes beside
	CHECK_FALSE(caster.cast(0, 0, -1, 0, 50).hit);	// behind
	CHECK_FALSE(caster.cast(0, 0, 1, 0, 4.9).hit);	// beyond max range
	CHECK_FALSE(caster.cast(5.0, 0.0, 1, 0, 50).hit);  // from inside
}

TEST_CASE("CylinderCaster: grid index gives exactly the brute-force hits", "[sim]")
{
	std::mt19937_64 rng(42);
	std::uniform_real_distribution<double> pos(-20, 20), rad(0.005, 0.4), ang(-M_PI, M_PI);
	for (double cell : {0.25, 1.0, 3.0})
	{
		std::vector<Circle> circles;
		for (int i = 0; i < 600; ++i) circles.push_back({pos(rng), pos(rng), rad(rng), i});
		const CylinderCaster caster(circles, cell);
		int hits = 0;
		for (int k = 0; k < 4000; ++k)
		{
			const double ox = 1.5 * pos(rng), oy = 1.5 * pos(rng), a = ang(rng);
			const double maxRange = (k % 3 == 0) ? 5.0 : 60.0;
			const CircleHit g = caster.cast(ox, oy, std::cos(a), std::sin(a), maxRange);
			const CircleHit b = caster.castBruteForce(ox, oy, std::cos(a), std::sin(a), maxRange);
			REQUIRE(g.hit == b.hit);
			if (!g.hit) continue;
			++hits;
			CHECK(g.id == b.id);
			CHECK(g.range == b.range);
			// castAll's first element is the same hit, and its list is sorted.
			std::vector<CircleHit> all;
			caster.castAll(ox, oy, std::cos(a), std::sin(a), maxRange, all);
			REQUIRE_FALSE(all.empty());
			CHECK(all.front().id == g.id);
			for (std::size_t i = 1; i < all.size(); ++i) CHECK(all[i - 1].range <= all[i].range);
		}
		CHECK(hits > 500);	// the comparison exercised real hits
	}
}
