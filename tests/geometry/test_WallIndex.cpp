#include <catch2/catch.hpp>

#include "libspf/core/Error.h"
#include "libspf/map/SyntheticVineyard.h"
#include "libspf/geometry/WallIndex.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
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

constexpr double kRandomExtent = 30.0;	//!< [m] side of the random maps

// The random maps of the comparisons: 6 (times the stress factor) of 150-400 walls, indexed
// with cells of 1, 0.37 and 2.5 m.
template <typename Fn>
void forEachRandomMap(std::mt19937_64& rng, Fn&& fn)
{
	for (int mapNo = 0; mapNo < 6 * stressFactor(); ++mapNo)
	{
		const auto walls = randomWalls(rng, 150 + 50 * (mapNo % 6), kRandomExtent);
		const double cellSize = std::array<double, 3>{1.0, 0.37, 2.5}[mapNo % 3];
		const WallIndex index(walls, cellSize);
		fn(mapNo, walls, index);
	}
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
	forEachRandomMap(rng, [&](int mapNo, const std::vector<Wall>& walls, const WallIndex& index) {
		std::uniform_real_distribution<double> pos(-5.0, kRandomExtent + 5.0);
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
	});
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

namespace
{
// A fan of rays from (ox, oy) at the given angles, cast with castFan and with brute force
// (on the same direction vectors: brute force computes cos/sin of the angle, as here).
Mismatches compareFan(const WallIndex& index, const std::vector<Wall>& walls, double ox, double oy,
					  const std::vector<double>& angles, double maxRange,
					  WallIndex::FanScratch& scratch)
{
	std::vector<double> dx(angles.size()), dy(angles.size());
	for (std::size_t i = 0; i < angles.size(); ++i)
	{
		dx[i] = std::cos(angles[i]);
		dy[i] = std::sin(angles[i]);
	}
	std::vector<RayHit> out(angles.size());
	index.castFan(ox, oy, dx.data(), dy.data(), angles.size(), maxRange, out.data(), scratch);
	Mismatches m;
	for (std::size_t i = 0; i < angles.size(); ++i)
	{
		const RayHit b = castRayBruteForce(walls, ox, oy, angles[i], maxRange);
		++m.total;
		if (b.hit) ++m.hits;
		if (out[i].hit != b.hit) ++m.hit;
		if (out[i].wall != b.wall || out[i].cls != b.cls) ++m.wall;
		const double d = std::abs(out[i].range - b.range);
		m.maxRangeDiff = std::max(m.maxRangeDiff, d);
		if (d > 1e-9) ++m.range;
	}
	return m;
}

void add(Mismatches& total, const Mismatches& m)
{
	total.hit += m.hit;
	total.wall += m.wall;
	total.range += m.range;
	total.total += m.total;
	total.hits += m.hits;
	total.maxRangeDiff = std::max(total.maxRangeDiff, m.maxRangeDiff);
}
}  // namespace

TEST_CASE("WallIndex: fans of rays (castFan) identical to brute force on random maps",
		  "[map][raycast]")
{
	std::mt19937_64 rng(99173);
	std::uniform_real_distribution<double> ang(-M_PI, M_PI), u01(0.0, 1.0);
	WallIndex::FanScratch scratch;	// shared by every map: the scratch must not carry over
	forEachRandomMap(rng, [&](int mapNo, const std::vector<Wall>& walls, const WallIndex& index) {
		std::uniform_real_distribution<double> pos(-5.0, kRandomExtent + 5.0);
		Mismatches m;
		for (int fan = 0; fan < 60 * stressFactor(); ++fan)
		{
			const Wall& w = walls[rng() % walls.size()];
			const double s = u01(rng);
			double ox, oy;
			switch (fan % 5)
			{
				case 0:	 // on a wall endpoint
					ox = w.x0, oy = w.y0;
					break;
				case 1:	 // on a wall
					ox = w.x0 + s * (w.x1 - w.x0), oy = w.y0 + s * (w.y1 - w.y0);
					break;
				case 2:	 // on a cell corner
					ox = std::floor(pos(rng)), oy = std::floor(pos(rng));
					break;
				default:
					ox = pos(rng), oy = pos(rng);
			}
			// A scan (evenly spaced, rotated), plus rays aimed exactly at wall endpoints,
			// along walls and along the axes.
			std::vector<double> angles;
			const double phase = ang(rng);
			for (int i = 0; i < 361; ++i) angles.push_back(phase + 2 * M_PI * i / 361);
			for (int i = 0; i < 40; ++i)
			{
				const Wall& t = walls[rng() % walls.size()];
				angles.push_back(std::atan2(t.y1 - oy, t.x1 - ox));
				angles.push_back(std::atan2(t.y0 - oy, t.x0 - ox));
				angles.push_back(std::atan2(t.y1 - t.y0, t.x1 - t.x0));
			}
			for (int q = 0; q < 4; ++q) angles.push_back(q * M_PI / 2);
			const double maxRange = std::array<double, 4>{5.0, 40.0, 0.0, 1.3}[fan % 4];
			add(m, compareFan(index, walls, ox, oy, angles, maxRange, scratch));
		}
		INFO("map " << mapNo << ": " << m.total << " rays, " << m.hits << " hits, max range diff "
					<< m.maxRangeDiff);
		CHECK(m.hit == 0);
		CHECK(m.wall == 0);
		CHECK(m.range == 0);
		CHECK(m.hits > m.total / 5);
	});
}

TEST_CASE("WallIndex: castFan in a vineyard equals castDirection, whatever the origin",
		  "[map][raycast]")
{
	spf::SyntheticVineyardSpec spec = spf::riseholmeLikeSpec();
	spec.rows = 6;
	const auto geom = spf::makeSyntheticVineyard(spec);
	const WallIndex index(geom.walls);
	std::mt19937_64 rng(11);
	std::uniform_real_distribution<double> x(-8, 25), y(-8, 21), ang(-M_PI, M_PI);
	WallIndex::FanScratch scratch;
	const int beams = 1083;
	std::vector<double> dx(beams), dy(beams);
	std::vector<RayHit> out(beams);
	int hits = 0, mismatches = 0;
	for (int fan = 0; fan < 100; ++fan)
	{
		// Origins in and around the vineyard (some outside the grid), directions as the
		// likelihood computes them: the scan's bearings rotated by the sensor's heading.
		const double ox = x(rng), oy = y(rng), c = std::cos(ang(rng)), s = std::sin(ang(rng));
		const double n = std::hypot(c, s);
		for (int i = 0; i < beams; ++i)
		{
			const double b = -M_PI + 2 * M_PI * i / beams;
			dx[i] = (c * std::cos(b) - s * std::sin(b)) / n;
			dy[i] = (s * std::cos(b) + c * std::sin(b)) / n;
		}
		index.castFan(ox, oy, dx.data(), dy.data(), beams, 5.0, out.data(), scratch);
		for (int i = 0; i < beams; ++i)
		{
			const RayHit a = index.castDirection(ox, oy, dx[i], dy[i], 5.0);
			hits += a.hit;
			if (a.hit != out[i].hit || a.wall != out[i].wall || a.cls != out[i].cls ||
				a.range != out[i].range)
				++mismatches;
		}
	}
	CHECK(mismatches == 0);
	CHECK(hits > 100 * beams / 4);
}

TEST_CASE("WallIndex: castFan edge cases take the single-ray path and agree with it",
		  "[map][raycast]")
{
	const std::vector<Wall> walls = {wall(2, -1, 2, 1, LandmarkClass::Pole), wall(-3, -3, -3, 3)};
	const WallIndex index(walls);
	WallIndex::FanScratch scratch;
	auto fanOf = [&](double ox, double oy, std::vector<double> dx, std::vector<double> dy,
					 double maxRange) {
		std::vector<RayHit> out(dx.size());
		index.castFan(ox, oy, dx.data(), dy.data(), dx.size(), maxRange, out.data(), scratch);
		for (std::size_t i = 0; i < dx.size(); ++i)
		{
			const RayHit a = index.castDirection(ox, oy, dx[i], dy[i], maxRange);
			CHECK(a.hit == out[i].hit);
			CHECK(a.wall == out[i].wall);
			CHECK(a.range == out[i].range);
		}
		return out;
	};
	// 20 rays along +x, one of them not a unit vector, one NaN, one zero.
	std::vector<double> dx(20, 1.0), dy(20, 0.0);
	dx[3] = 2.0;
	dx[4] = std::nan("");
	dx[5] = 0.0;
	auto out = fanOf(0, 0, dx, dy, 5.0);
	CHECK(out[0].hit);
	CHECK(out[0].range == Approx(2.0).margin(1e-12));
	CHECK(out[0].cls == LandmarkClass::Pole);
	CHECK(out[3].hit);	// (2, 0) reaches the wall at t = 1
	CHECK(out[3].range == Approx(1.0).margin(1e-12));
	CHECK_FALSE(out[4].hit);
	CHECK_FALSE(out[5].hit);
	// Few rays, a non-finite or negative range, an origin far away, an infinite range.
	fanOf(0, 0, {1.0, -1.0}, {0.0, 0.0}, 5.0);
	CHECK_FALSE(fanOf(0, 0, dx, dy, -1.0)[0].hit);
	CHECK_FALSE(fanOf(std::nan(""), 0, dx, dy, 5.0)[0].hit);
	CHECK(fanOf(-100, 0, dx, dy, 200.0)[0].hit);
	CHECK_FALSE(fanOf(-100, 0, dx, dy, 50.0)[0].hit);
	CHECK(fanOf(0, 0, dx, dy, std::numeric_limits<double>::infinity())[0].hit);
	// The empty index.
	const WallIndex empty;
	std::vector<RayHit> none(dx.size());
	empty.castFan(0, 0, dx.data(), dy.data(), dx.size(), 5.0, none.data(), scratch);
	CHECK_FALSE(none[0].hit);
	CHECK(none[0].range == 5.0);
}
