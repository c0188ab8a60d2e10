#include <catch2/catch.hpp>

#include <cmath>

#include "libspf/localization/SemanticLocalizer.h"
#include "libspf/map/CSemanticWallMap.h"

namespace
{
// Four rows along y at x = 0, 3, 6, 9 (spacing 3 m), landmarks every metre from y = 0 to 10.
std::shared_ptr<const spf::CSemanticWallMap> fourRows()
{
	spf::MapGeometry g;
	g.origin = spf::GeoOrigin(53.268, -0.524, 0.0);
	for (int r = 0; r < 4; ++r)
	{
		g.rowNames.push_back("row_" + std::to_string(r + 1));
		for (int k = 0; k <= 10; ++k)
			g.landmarks.push_back({3.0 * r, double(k), spf::LandmarkClass::Trunk, r, "r" + std::to_string(r) + "_" + std::to_string(k)});
		for (int k = 0; k < 10; ++k) g.walls.push_back({3.0 * r, double(k), 3.0 * r, k + 1.0, spf::LandmarkClass::Trunk, r});
	}
	return std::make_shared<spf::CSemanticWallMap>(g);
}

spf::CObservationSemanticScan::Ptr fixAt(const spf::GeoOrigin& origin, double x, double y, double sigma, double t)
{
	auto s = std::make_shared<spf::CObservationSemanticScan>();
	s->timestamp = mrpt::Clock::fromDouble(t);
	s->hasGps = true;
	s->gps = origin.toGeodetic({x, y, 0.0});
	s->gpsSigma = sigma;
	return s;
}
/** Starts the filter in the corridor centred on x = 1.5 with a precise fix, then feeds fixes
 * two corridors east (x = 7.5, sigma 1 m: normalised squared residual 36) until it re-seeds;
 * returns the number of particles re-seeded (0: it never did within 3 s). */
std::size_t stepUntilReseeded(spf::SemanticLocalizer& loc, const spf::GeoOrigin& origin)
{
	if (!loc.step(0.0, std::nullopt, fixAt(origin, 1.5, 5.0, 0.05, 0.0)).initialised) return 0;
	for (double t = 0.3; t < 3.0; t += 0.3)
		if (const std::size_t n = loc.step(t, std::nullopt, fixAt(origin, 7.5, 5.0, 1.0, t)).reseeded) return n;
	return 0;
}
}  // namespace

TEST_CASE("Recovery: corridor copies of the set land the whole row spacings towards the fixes", "[localization]")
{
	const auto map = fourRows();
	spf::TLocalizerOptions o;
	o.adaptiveSampleSize = false;
	o.fixedSampleSize = 200;
	o.headingAlignTravelM = 0;	// heading from the filter alone: no re-draw to interfere
	o.initSigmaScale = 1.0;
	o.aliasingFraction = 0;	 // no shadows: only the recovery moves particles across rows
	o.recoveryWindowS = 10;
	o.recoveryThreshold = 6;
	o.recoveryCooldownS = 0;
	o.recoveryFraction = 0.4;
	o.recoveryCorridorShare = 1.0;
	spf::SemanticLocalizer loc(map, o, 7);

	const auto& origin = map->geometry().origin;
	const std::size_t reseeded = stepUntilReseeded(loc, origin);
	REQUIRE(reseeded == 80);  // 0.4 x 200

	// Every replaced particle is a copy moved by exactly two spacings (6 m): positions near
	// x = 7.5 and y = 5, none scattered around the fix's sigma in between.
	std::size_t moved = 0, original = 0, other = 0;
	for (const auto& p : loc.particles().m_particles)
	{
		if (std::abs(p.d.x - 7.5) < 0.5 && std::abs(p.d.y - 5.0) < 0.5) ++moved;
		else if (std::abs(p.d.x - 1.5) < 0.5 && std::abs(p.d.y - 5.0) < 0.5) ++original;
		else ++other;
	}
	CHECK(moved == 80);
	CHECK(original == 120);
	CHECK(other == 0);

	SECTION("with corridor_share 0 they are drawn around the fix instead")
	{
		o.recoveryCorridorShare = 0;
		spf::SemanticLocalizer plain(map, o, 7);
		const std::size_t n = stepUntilReseeded(plain, origin);
		REQUIRE(n == 80);
		std::size_t spread = 0;
		for (const auto& p : plain.particles().m_particles)
			if (std::abs(p.d.x - 1.5) >= 0.5 && std::hypot(p.d.x - 7.5, p.d.y - 5.0) < 5.0) ++spread;
		CHECK(spread == 80);
	}
}
