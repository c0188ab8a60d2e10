#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "libspf/sim/Site.h"
#include "libspf/sim/World.h"

using namespace spf::sim;

namespace
{
// A large Riseholme-like block: enough cylinders for statistics.
Site bigSite()
{
	LayoutParams lp;
	lp.rows = 20;
	lp.rowLength = 40;
	return siteFromLayout(lp);
}

struct RowFramePoint
{
	double s, l;
};

RowFramePoint inRowFrame(const Site& site, const Cylinder& c)
{
	RowFramePoint p{};
	site.frame.toRowFrame(c.x, c.y, p.s, p.l);
	return p;
}
}  // namespace

TEST_CASE("Site: a parametric layout honours rows, spacings, posts, bearing and curvature", "[sim]")
{
	LayoutParams lp;
	lp.rows = 5;
	lp.rowLength = 12;
	lp.rowSpacing = 3;
	lp.vineSpacing = 1;
	lp.postEvery = 3;
	lp.rowBearingDeg = 30;
	lp.curvature = 0.02;
	const Site site = siteFromLayout(lp);
	REQUIRE(site.rows.size() == 5);
	REQUIRE(site.landmarks.size() == 5 * 13);  // 12 pitches of 1 m: 13 plants/posts a row
	// The row direction is the compass bearing (clockwise from north): ENU (sin b, cos b).
	CHECK(site.frame.ux == Approx(std::sin(30 * M_PI / 180)));
	CHECK(site.frame.uy == Approx(std::cos(30 * M_PI / 180)));
	for (int r = 0; r < 5; ++r)
	{
		INFO("row " << r);
		// Rows left to right looking along the bearing, 3 m apart.
		if (r > 0) CHECK(site.rows[r].l - site.rows[r - 1].l == Approx(3.0));
		int k = 0;
		for (const auto& lm : site.landmarks)
		{
			if (lm.row != r) continue;
			// Post pattern P ttt P ttt P ttt P: a post every 3 vines and at the row end.
			CHECK((lm.cls == spf::LandmarkClass::Pole) == (k % 4 == 0));
			// The bow: lateral offset curvature * s^2 / 2 from the straight line along the
			// bearing, measured directly in ENU (not through the frame's inverse).
			const double dx = lm.x - site.frame.ox, dy = lm.y - site.frame.oy;
			const double along = dx * site.frame.ux + dy * site.frame.uy;
			const double across = dx * site.frame.nx + dy * site.frame.ny;
			CHECK(along == Approx(-6.0 + k).margin(1e-9));	// 1 m pitch
			CHECK(across - site.rows[r].l == Approx(0.5 * 0.02 * along * along).margin(1e-9));
			++k;
		}
		CHECK(k == 13);
	}
	// Looking along the bearing (30 deg), "right" is ENU (cos b, -sin b): row 2 lies there from row 1.
	const auto& a = site.landmarks[0];
	const auto& b = site.landmarks[13];
	CHECK((b.x - a.x) * std::cos(30 * M_PI / 180) - (b.y - a.y) * std::sin(30 * M_PI / 180) == Approx(3.0).margin(1e-9));
	// The geodetic origin is the configured one.
	CHECK(site.origin.latDeg() == Approx(lp.origin.lat_deg));
	CHECK(site.origin.lonDeg() == Approx(lp.origin.lon_deg));
}

TEST_CASE("World: trunk and post diameters span their configured ranges", "[sim]")
{
	const Site site = bigSite();
	WorldParams wp;	 // defaults: trunks 3-10 cm, posts 7.5-12.5 cm
	std::mt19937_64 rng(4);
	const World w = buildWorld(site, wp, rng);
	double tMin = 1, tMax = 0, pMin = 1, pMax = 0;
	int trunks = 0, posts = 0;
	for (const auto& c : w.cylinders)
	{
		REQUIRE(c.landmark >= 0);  // no clutter configured
		const double d = 2 * c.r;
		if (c.kind == CylinderKind::Trunk)
			tMin = std::min(tMin, d), tMax = std::max(tMax, d), ++trunks;
		else
		{
			REQUIRE(c.kind == CylinderKind::Pole);
			pMin = std::min(pMin, d), pMax = std::max(pMax, d), ++posts;
		}
	}
	REQUIRE(trunks > 500);
	REQUIRE(posts > 150);
	CHECK(tMin >= 0.03);
	CHECK(tMax <= 0.10);
	CHECK(tMin < 0.031);  // the whole range is used
	CHECK(tMax > 0.099);
	CHECK(pMin >= 0.075);
	CHECK(pMax <= 0.125);
	CHECK(pMin < 0.077);
	CHECK(pMax > 0.123);
}

TEST_CASE("World: missing vines leave the survey's vines out of the world, never posts", "[sim]")
{
	const Site site = bigSite();
	WorldParams wp;
	wp.missingVines = 0.2;
	std::mt19937_64 rng(5);
	const World w = buildWorld(site, wp, rng);
	int vines = 0, missing = 0;
	for (std::size_t i = 0; i < site.landmarks.size(); ++i)
	{
		if (site.landmarks[i].cls == spf::LandmarkClass::Pole)
		{
			CHECK(w.landmarkPresent[i]);
			continue;
		}
		++vines;
		missing += !w.landmarkPresent[i];
	}
	REQUIRE(vines > 500);
	CHECK(static_cast<double>(missing) / vines == Approx(0.2).margin(0.04));
	// The cylinders are exactly the present landmarks.
	int present = 0;
	for (const auto& c : w.cylinders)
	{
		REQUIRE(c.landmark >= 0);
		CHECK(w.landmarkPresent[c.landmark]);
		++present;
	}
	CHECK(present == static_cast<int>(site.landmarks.size()) - missing);
}

TEST_CASE("World: weeds, the foliage band and headland objects where and as dense as configured", "[sim]")
{
	const Site site = bigSite();
	WorldParams wp;
	wp.weedsPerM2 = 0.5;
	wp.foliagePerM = 10;
	wp.foliageHalfWidth = 0.3;
	wp.headlandObjects = 12;
	wp.headlandDepth = 6;
	// A keep-out strip along the first corridor (stands for the driven path).
	const double laneL = 0.5 * (site.rows[0].l + site.rows[1].l);
	const auto nearPath = [&](double x, double y, double r) {
		double s, l;
		site.frame.toRowFrame(x, y, s, l);
		return std::abs(l - laneL) < 0.35 + r;
	};
	std::mt19937_64 rng(6);
	const World w = buildWorld(site, wp, rng, nearPath);
	const double sBegin = site.rows.front().sBegin, sEnd = site.rows.front().sEnd;
	const double spacing = site.rows[1].l - site.rows[0].l;
	int weeds = 0, foliage = 0, objects = 0;
	for (const auto& c : w.cylinders)
	{
		if (c.landmark >= 0) continue;
		const RowFramePoint p = inRowFrame(site, c);
		CHECK_FALSE(nearPath(c.x, c.y, c.r));
		switch (c.kind)
		{
			case CylinderKind::Weed:
				++weeds;
				CHECK(c.r >= wp.weedRadiusMin);
				CHECK(c.r <= wp.weedRadiusMax);
				CHECK(c.z0 == 0);
				CHECK(c.z1 <= wp.weedHeightMax);
				break;
			case CylinderKind::Foliage:
			{
				++foliage;
				// Within the band of some row, inside the row's extent, at band height.
				double nearest = 1e9;
				for (const auto& row : site.rows) nearest = std::min(nearest, std::abs(p.l - row.l));
				CHECK(nearest <= wp.foliageHalfWidth + 1e-9);
				CHECK(p.s >= sBegin - 1e-9);
				CHECK(p.s <= sEnd + 1e-9);
				CHECK(c.z0 >= wp.foliageZMin);
				CHECK(c.z1 <= wp.foliageZMax + 0.02);
				break;
			}
			case CylinderKind::HeadlandObject:
				++objects;
				// Beyond the row ends (at least 30 % of the headland depth), in the headlands.
				CHECK((p.s >= sEnd + 0.3 * wp.headlandDepth - 1e-9 || p.s <= sBegin - 0.3 * wp.headlandDepth + 1e-9));
				CHECK(std::abs(p.s) <= sEnd + wp.headlandDepth + 1e-9);
				break;
			default: FAIL("a landmark kind without a landmark");
		}
	}
	CHECK(objects == 12);
	// Weeds: Poisson over block + headlands (one row spacing beyond the outer rows), minus the
	// keep-out strip (0.7 m wide plus the radius along the block and headlands) and the
	// landmarks' neighbourhood.
	const double s0 = sBegin - wp.headlandDepth, s1 = sEnd + wp.headlandDepth;
	const double l0 = site.rows.front().l - spacing, l1 = site.rows.back().l + spacing;
	const double expectedWeeds = wp.weedsPerM2 * (s1 - s0) * ((l1 - l0) - 0.72);
	CHECK(weeds == Approx(expectedWeeds).epsilon(0.05));
	// Foliage: 10 per metre of every row, minus the few that fall on a trunk.
	const double rowMetres = site.rows.size() * (sEnd - sBegin);
	CHECK(foliage == Approx(wp.foliagePerM * rowMetres).epsilon(0.05));
	CHECK(foliage < wp.foliagePerM * rowMetres * 1.02);

	// A season: the same world with no foliage has none, and other clutter is unchanged in kind.
	WorldParams winter = wp;
	winter.foliagePerM = 0;
	std::mt19937_64 rng2(6);
	const World ww = buildWorld(site, winter, rng2, nearPath);
	CHECK(std::none_of(ww.cylinders.begin(), ww.cylinders.end(), [](const Cylinder& c) { return c.kind == CylinderKind::Foliage; }));
}
