// The corridor switch (aliasing.corridor_switch) on a synthetic vineyard: a filter settled in
// one corridor whose fixes keep saying "one row over" moves there, and one whose fixes agree
// stays, with and without the switch.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "libspf/localization/SemanticLocalizer.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SyntheticVineyard.h"

using namespace spf;

namespace
{
struct Run
{
	mrpt::math::TPose2D last;
	int switches = 0, firstSwitchStep = -1;
};

// The robot stands still in mid-corridor between rows 4 and 5 (y = 11.25) heading along +x. The
// set starts tightly around the first fix; later fixes are at y = 11.25 + gpsOffset, all with
// sigma 1 m. Scans carry no beams: only the GPS informs the filter.
Run run(bool corridorSwitch, double gpsOffset, int steps)
{
	const auto spec = riseholmeLikeSpec();
	auto map = std::make_shared<CSemanticWallMap>(makeSyntheticVineyard(spec));
	TLocalizerOptions o;
	o.aliasingFraction = 0;
	o.recoveryEnabled = false;
	o.headingAlignTravelM = 0;
	o.initSigmaScale = 0.1;  // the set starts within 0.1 m of the first fix
	o.corridorSwitch = corridorSwitch;
	o.corridorSwitchMemoryS = 30;
	o.corridorSwitchThreshold = 60;
	SemanticLocalizer loc(map, o, 3);
	Run r;
	const double y0 = 11.25;
	for (int k = 0; k < steps; ++k)
	{
		auto scan = CObservationSemanticScan::Create();
		scan->hasGps = true;
		const double y = k == 0 ? y0 : y0 + gpsOffset;
		scan->gps = spec.origin.toGeodetic({8.5, y, 0.0});
		scan->gpsSigma = 1.0;
		const auto step = loc.step(k / 3.4, mrpt::poses::CPose2D(0, 0, 0), scan);
		if (step.corridorSwitch)
		{
			++r.switches;
			if (r.firstSwitchStep < 0) r.firstSwitchStep = k;
		}
		r.last = step.pose;
	}
	return r;
}
}  // namespace

TEST_CASE("Corridor switch: fixes one row over move the set there", "[localization]")
{
	// Per fix the evidence grows by 2.5^2 / 2 = 3.1 nats: the threshold of 60 after ~20 fixes
	// (the estimate itself drifts towards the fixes a little, which slows it slightly).
	const Run r = run(true, 2.5, 60);
	CHECK(r.switches == 1);
	CHECK(r.firstSwitchStep >= 15);
	CHECK(r.firstSwitchStep <= 40);
	CHECK(std::abs(r.last.y - (11.25 + 2.5)) < 0.5);
	// Without the switch the particles, all in the first corridor, stay there.
	const Run off = run(false, 2.5, 60);
	CHECK(off.switches == 0);
	CHECK(std::abs(off.last.y - 11.25) < 1.0);
}

TEST_CASE("Corridor switch: fixes that agree, or lean less than half a row, never switch", "[localization]")
{
	CHECK(run(true, 0.0, 200).switches == 0);
	CHECK(run(true, 1.0, 200).switches == 0);  // evidence per fix (1 - 2.25) / 2 < 0
}


// After a kidnap past a headland turn the robot drives the other way: with
// recovery.reverse_fraction the re-seeded particles carry both headings.
TEST_CASE("Recovery re-seeding: a share of the particles takes the reversed heading", "[localization]")
{
	const auto spec = riseholmeLikeSpec();
	auto map = std::make_shared<CSemanticWallMap>(makeSyntheticVineyard(spec));
	for (const double reverse : {0.0, 0.5})
	{
		TLocalizerOptions o;
		o.aliasingFraction = 0;
		o.headingAlignTravelM = 0;
		o.initSigmaScale = 0.1;
		o.recoveryReverseFraction = reverse;
		SemanticLocalizer loc(map, o, 5);
		std::size_t reseeded = 0;
		for (int k = 0; k < 40 && !reseeded; ++k)
		{
			auto scan = CObservationSemanticScan::Create();
			scan->hasGps = true;
			// the first fix at x = 2, the later ones 10 m further along: the set is far off
			scan->gps = spec.origin.toGeodetic({k == 0 ? 2.0 : 12.0, 11.25, 0.0});
			scan->gpsSigma = 1.0;
			reseeded = loc.step(k / 3.4, mrpt::poses::CPose2D(0, 0, 0), scan).reseeded;
		}
		REQUIRE(reseeded > 0);
		// Headings near the new fix: their axis (mean of the doubled angles) splits them into the
		// two directions along it; count the minority direction.
		std::size_t near = 0, reversed = 0;
		double sx = 0, sy = 0;
		for (const auto& p : loc.particles().m_particles)
			if (std::hypot(p.d.x - 12.0, p.d.y - 11.25) < 4.0) sx += std::cos(2 * p.d.phi), sy += std::sin(2 * p.d.phi);
		const double axis = 0.5 * std::atan2(sy, sx);
		std::size_t forward = 0;
		for (const auto& p : loc.particles().m_particles)
		{
			if (std::hypot(p.d.x - 12.0, p.d.y - 11.25) >= 4.0) continue;
			++near;
			(std::cos(p.d.phi - axis) > 0 ? forward : reversed)++;
		}
		reversed = std::min(forward, reversed);
		INFO("reverse_fraction " << reverse << ": " << reversed << " of " << near << " near the fix reversed");
		REQUIRE(near >= reseeded / 2);
		if (reverse == 0)
			CHECK(reversed < near / 10);
		else
			CHECK((reversed > near / 3 && reversed < 2 * near / 3));
	}
}
