#include <catch2/catch.hpp>

#include "libspf/core/Error.h"
#include "libspf/map/SyntheticVineyard.h"
#include "libspf/map/WallIndex.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <random>

using spf::castRayBruteForce;
using spf::LandmarkClass;
using spf::RayHit;
using spf::Wall;
using spf::WallIndex;

namespace
{
// SPF_RAYCAST_STRESS=N multiplies the random comparisons by N (for long runs by hand).
int stressFactor()
{
	const char* s = std::getenv("SPF_RAYCAST_STRESS");
	return s ? std::max(1, std::atoi(s)) : 1;
}

Wall wall(double x0, double y0, double x1, double y1, LandmarkClass c = LandmarkClass::Trunk)
{
	return {x0, y0, x1, y1, c, 0};
}

// Casts with the index and with brute force and checks they agree; returns the hit.
RayHit castBoth(const WallIndex& index, const std::vector<Wall>& walls, double ox, double oy,
				double angle, double maxRange)
{
	const RayHit a = index.cast(ox, oy, angle, maxRange);
	const RayHit b = castRayBruteForce(walls, ox, oy, angle, maxRange);
	CHECK(a.hit == b.hit);
	CHECK(a.wall == b.wall);
	CHECK(a.cls == b.cls);
	CHECK(std::abs(a.range - b.range) <= 1e-9);
	return a;
}

struct Mismatches
{
	int hit = 0, wall = 0, range = 0, total = 0, hits = 0;
	double maxRangeDiff = 0;
};

void compare(const WallIndex& index, const std::vector<Wall>& walls, double ox, double oy,
			 double angle, double maxRange, Mismatches& m)
{
	const RayHit a = index.cast(ox, oy, angle, maxRange);
	const RayHit b = castRayBruteForce(walls, ox, oy, angle, maxRange);
	++m.total;
	if (b.hit) ++m.hits;
	if (a.hit != b.hit) ++m.hit;
	if (a.wall != b.wall || a.cls != b.cls) ++m.wall;
	const double d = std::abs(a.range - b.range);
	m.maxRangeDiff = std::max(m.maxRangeDiff, d);
	if (d > 1e-9) ++m.range;
}

// Random map with the degenerate cases ray casting must survive: chains of walls sharing
// vertices, axis-aligned and zero-length walls, duplicates, crossings, long walls.
std::vector<Wall> randomWalls(std::mt19937_64& rng, int n, double extent)
{
	std::uniform_real_distribution<double> pos(0.0, extent), len(0.0, 4.0), ang(-M_PI, M_PI);
	std::uniform_int_distribution<int> kind(0, 9), cls(0, 2);
	std::vector<Wall> walls;
	while (int(walls.size()) < n)
	{
		const auto c = static_cast<LandmarkClass>(cls(rng));
		const double x = pos(rng), y = pos(rng);
		switch (kind(rng))
		{
			case 0:	 // axis-aligned, on integer (cell boundary) coordinates
			{
				const double xi = std::floor(x), yi = std::floor(y);
				walls.push_back(rng() % 2 ? wall(xi, yi, xi + 3, yi, c) : wall(xi, yi, xi, yi + 3, c));
				break;
			}
			case 1:	 // zero length
				walls.push_back(wall(x, y, x, y, c));
				break;
			case 2:	 // duplicate of an existing wall
				if (!walls.empty()) walls.push_back(walls[rng() % walls.size()]);
				break;
			case 3:	 // chain of 5 sharing vertices (a vineyard row)
			{
				const double a = ang(rng), l = len(rng) + 0.5;
				for (int i = 0; i < 5; ++i)
					walls.push_back(wall(x + i * l * std::cos(a), y + i * l * std::sin(a),
										 x + (i + 1) * l * std::cos(a), y + (i + 1) * l * std::sin(a), c));
				break;
			}
			case 4:	 // long wall
			{
				const double a = ang(rng);
				walls.push_back(wall(x, y, x + 25 * std::cos(a), y + 25 * std::sin(a), c));
				break;
			}
			default:
			{
				const double a = ang(rng), l = len(rng);
				walls.push_back(wall(x, y, x + l * std::cos(a), y + l * std::sin(a), c));
			}
		}
	}
	return walls;
}
}  // namespace

TEST_CASE("WallIndex: perpendicular hit, max range and miss", "[map][raycast]")
{
	const std::vector<Wall> walls = {wall(2, -1, 2, 1, LandmarkClass::Pole)};
	const WallIndex index(walls);
	RayHit h = castBoth(index, walls, 0, 0, 0.0, 5.0);
	CHECK(h.hit);
	CHECK(h.range == Approx(2.0).margin(1e-12));
	CHECK(h.cls == LandmarkClass::Pole);
	CHECK(h.wall == 0);

	h = castBoth(index, walls, 0, 0, 0.0, 1.5);	 // wall beyond max range
	CHECK_FALSE(h.hit);
	CHECK(h.range == 1.5);
	CHECK(h.wall == -1);
	CHECK(h.cls == LandmarkClass::Background);

	h = castBoth(index, walls, 0, 0, 0.0, 2.0);	 // exactly at max range: a hit
	CHECK(h.hit);

	h = castBoth(index, walls, 0, 0, M_PI, 5.0);  // pointing away
	CHECK_FALSE(h.hit);
	h = castBoth(index, walls, 0, 0, std::atan2(1.5, 2.0), 5.0);  // passes beyond the end
	CHECK_FALSE(h.hit);
}

TEST_CASE("WallIndex: endpoints and shared vertices", "[map][raycast]")
{
	// Two walls sharing the vertex (2, 0); a third one behind them.
	const std::vector<Wall> walls = {wall(2, -1, 2, 0), wall(2, 0, 2, 1, LandmarkClass::Pole),
									 wall(3, -5, 3, 5)};
	const WallIndex index(walls);
	RayHit h = castBoth(index, walls, 0, 0, 0.0, 5.0);	// straight through the shared vertex
	CHECK(h.hit);
	CHECK(h.wall == 0);	 // tie in range: lowest index
	CHECK(h.range == Approx(2.0).margin(1e-12));

	h = castBoth(index, walls, 0, 0, std::atan2(1.0, 2.0), 5.0);  // at the far endpoint (2, 1)
	CHECK(h.hit);
	CHECK(h.wall == 1);
	CHECK(h.range == Approx(std::sqrt(5.0)).margin(1e-12));

	h = castBoth(index, walls, 0, 0, std::atan2(-1.0, 2.0), 5.0);  // endpoint (2, -1)
	CHECK(h.wall == 0);

	// A V opening to the left: a ray into the apex cannot slip between the two walls.
	const std::vector<Wall> v = {wall(1, 1, 2, 0), wall(2, 0, 1, -1)};
	const WallIndex vi(v);
	h = castBoth(vi, v, 0, 0, 0.0, 5.0);
	CHECK(h.hit);
	CHECK(h.range == Approx(2.0).margin(1e-12));
}

TEST_CASE("WallIndex: parallel and collinear walls", "[map][raycast]")
{
	const std::vector<Wall> walls = {wall(1, 0, 3, 0), wall(1, 1, 3, 1)};
	const WallIndex index(walls);
	RayHit h = castBoth(index, walls, 0, 0, 0.0, 5.0);	// along the collinear wall
	CHECK(h.hit);
	CHECK(h.wall == 0);
	CHECK(h.range == Approx(1.0).margin(1e-12));

	h = castBoth(index, walls, 4, 0, M_PI, 5.0);  // collinear from the other side
	CHECK(h.hit);
	CHECK(h.range == Approx(1.0).margin(1e-12));

	h = castBoth(index, walls, 4, 0, 0.0, 5.0);	 // collinear, pointing away
	CHECK_FALSE(h.hit);

	h = castBoth(index, walls, 0, 0.5, 0.0, 5.0);  // parallel between both
	CHECK_FALSE(h.hit);

	h = castBoth(index, walls, 2, 0, 0.0, 5.0);	 // starting inside the collinear wall
	CHECK(h.hit);
	CHECK(h.range == 0.0);
}

TEST_CASE("WallIndex: a ray starting on a wall hits it at range 0", "[map][raycast]")
{
	const std::vector<Wall> walls = {wall(0, -1, 0, 1), wall(-3, -3, -3, 3)};
	const WallIndex index(walls);
	for (double a : {0.0, 0.3, 2.0, M_PI, -1.2})
	{
		const RayHit h = castBoth(index, walls, 0, 0, a, 5.0);
		CHECK(h.hit);
		CHECK(h.wall == 0);
		CHECK(h.range == 0.0);
	}
	// Starting on an endpoint too.
	const RayHit h = castBoth(index, walls, 0, 1, 0.7, 5.0);
	CHECK(h.hit);
	CHECK(h.range == 0.0);
}

TEST_CASE("WallIndex: nearest wall wins whatever the order; origins outside the grid",
		  "[map][raycast]")
{
	const std::vector<Wall> walls = {wall(10, -1, 10, 1, LandmarkClass::Pole), wall(4, -1, 4, 1)};
	const WallIndex index(walls);
	RayHit h = castBoth(index, walls, 0, 0, 0.0, 20.0);
	CHECK(h.wall == 1);
	CHECK(h.range == Approx(4.0).margin(1e-12));

	h = castBoth(index, walls, -100, 0, 0.0, 200.0);  // far outside the grid
	CHECK(h.wall == 1);
	CHECK(h.range == Approx(104.0).margin(1e-9));
	h = castBoth(index, walls, -100, 0, 0.0, 50.0);
	CHECK_FALSE(h.hit);
	h = castBoth(index, walls, 50, 50, 0.0, 1000.0);  // passes beside the grid
	CHECK_FALSE(h.hit);
}

TEST_CASE("WallIndex: empty index, bad input", "[map][raycast]")
{
	const WallIndex empty;
	CHECK_FALSE(empty.cast(0, 0, 0, 5).hit);
	CHECK(empty.cast(0, 0, 0, 5).range == 5.0);

	const std::vector<Wall> walls = {wall(2, -1, 2, 1)};
	const WallIndex index(walls);
	CHECK_FALSE(index.cast(std::nan(""), 0, 0, 5).hit);
	CHECK_FALSE(index.cast(0, 0, std::nan(""), 5).hit);
	CHECK_FALSE(index.cast(0, 0, 0, -1).hit);
	CHECK_FALSE(castRayBruteForce(walls, 0, 0, std::nan(""), 5).hit);

	CHECK_THROWS_AS(WallIndex(walls, 0.0), spf::Error);
	CHECK_THROWS_AS(WallIndex({wall(0, 0, std::nan(""), 1)}), spf::Error);
}

TEST_CASE("WallIndex: identical to brute force on random maps", "[map][raycast]")
{
	std::mt19937_64 rng(20240517);
	std::uniform_real_distribution<double> ang(-M_PI, M_PI), u01(0.0, 1.0);
	for (int mapNo = 0; mapNo < 6 * stressFactor(); ++mapNo)
	{
		const double extent = 30.0;
		const auto walls = randomWalls(rng, 150 + 50 * (mapNo % 6), extent);
		const double cellSize = std::array<double, 3>{1.0, 0.37, 2.5}[mapNo % 3];
		const WallIndex index(walls, cellSize);
		std::uniform_real_distribution<double> pos(-5.0, extent + 5.0);
		Mismatches m;
		for (int i = 0; i < 3000 * stressFactor(); ++i)
		{
			const double maxRange = (i % 5 == 0) ? 40.0 : 5.0;
			const Wall& w = walls[rng() % walls.size()];
			const double s = u01(rng);
			switch (i % 8)
			{
				case 0:	 // from a wall endpoint
					compare(index, walls, w.x0, w.y0, ang(rng), maxRange, m);
					break;
				case 1:	 // from a point on a wall
					compare(index, walls, w.x0 + s * (w.x1 - w.x0), w.y0 + s * (w.y1 - w.y0),
							ang(rng), maxRange, m);
					break;
				case 2:	 // aimed exactly at a wall endpoint
				{
					const double ox = pos(rng), oy = pos(rng);
					compare(index, walls, ox, oy, std::atan2(w.y1 - oy, w.x1 - ox), maxRange, m);
					break;
				}
				case 3:	 // along a wall (collinear)
					compare(index, walls, w.x0 - s * (w.x1 - w.x0), w.y0 - s * (w.y1 - w.y0),
							std::atan2(w.y1 - w.y0, w.x1 - w.x0), maxRange, m);
					break;
				case 4:	 // axis-aligned from a cell corner
					compare(index, walls, std::floor(pos(rng)), std::floor(pos(rng)),
							(rng() % 4) * M_PI / 2, maxRange, m);
					break;
				default:
					compare(index, walls, pos(rng), pos(rng), ang(rng), maxRange, m);
			}
		}
		INFO("map " << mapNo << ": " << m.total << " rays, " << m.hits << " hits, max range diff "
					<< m.maxRangeDiff);
		CHECK(m.hit == 0);
		CHECK(m.wall == 0);
		CHECK(m.range == 0);
		CHECK(m.hits > m.total / 4);  // the comparison must be about hits, not only misses
	}
}

TEST_CASE("WallIndex: identical to brute force in a vineyard, any cell size", "[map][raycast]")
{
	spf::SyntheticVineyardSpec spec = spf::riseholmeLikeSpec();
	spec.rows = 6;
	const auto geom = spf::makeSyntheticVineyard(spec);
	REQUIRE(geom.walls.size() == 6 * 15);
	std::mt19937_64 rng(7);
	std::uniform_real_distribution<double> x(-3, 20), y(-3, 16), ang(-M_PI, M_PI);
	for (double cell : {0.25, 1.0, 4.0, 50.0})
	{
		const WallIndex index(geom.walls, cell);
		Mismatches m;
		for (int i = 0; i < 4000; ++i) compare(index, geom.walls, x(rng), y(rng), ang(rng), 5.0, m);
		INFO("cell " << cell << ": " << m.hits << " hits of " << m.total);
		CHECK(m.hit == 0);
		CHECK(m.wall == 0);
		CHECK(m.range == 0);
		CHECK(m.hits > 1000);
	}
}
