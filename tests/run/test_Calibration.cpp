// The filter's state models the real errors: an odometry that over-rotates by 1.2 is learnt
// (rotation scale 1/1.2) on a simulated recording, an exact one stays at 1; and the smoother
// uses later observations to do better than the filter on a simulated run.

#include <catch2/catch.hpp>

#include <fstream>

#include "SimulatedScenario.h"
#include "libspf/run/LocalizationRun.h"

using namespace spf::test;

namespace
{
// cfg/sim/small.yaml with the odometry's heading scale error set, run for 50 s: the headland
// turn and 25 s of the next corridor, where a wrongly turned heading shows.
std::string smallWithHeadingScaleError(double error)
{
	std::string text = readFile(sourcePath("cfg/sim/small.yaml"));
	const auto at = text.find("max_duration: 25");
	REQUIRE(at != std::string::npos);
	text.replace(at, 16, "max_duration: 50");
	text += "odometry:\n  heading_scale_error: " + std::to_string(error) + "\n";
	const std::string path = scratchDir("scenario-hse-" + std::to_string(error)) + "/small-hse.yaml";
	writeFile(path, text);
	return path;
}

spf::LocalizationRunResult localize(const SimulatedScenario& s, bool smooth)
{
	spf::LocalizationRunSetup setup;
	setup.mapPath = s.map;
	setup.rawlogPath = s.rawlog;
	setup.configPath = sourcePath("cfg/camera.yaml");
	setup.gtPath = s.groundTruth;
	setup.seed = 1;
	setup.smooth = smooth;
	return spf::runLocalization(setup);
}
}  // namespace

TEST_CASE("Calibration: a 1.2x over-rotating odometry is learnt, an exact one is left alone", "[localization]")
{
	const auto over = localize(simulatedScenario(smallWithHeadingScaleError(0.2), 1), false);
	const auto exact = localize(simulatedScenario(smallWithHeadingScaleError(0.0), 1), false);
	INFO("over-rotating: scale " << over.finalRotationScale << " +- " << over.finalRotationScaleStd << ", APE "
								 << *over.apeRmse << " m; exact: scale " << exact.finalRotationScale << " +- "
								 << exact.finalRotationScaleStd << ", APE " << *exact.apeRmse << " m");
	CHECK(over.finalRotationScale == Approx(1 / 1.2).margin(0.05));
	CHECK(exact.finalRotationScale == Approx(1.0).margin(0.05));
}

TEST_CASE("Smoother: later observations make the smoothed trajectory better than the filter's", "[localization]")
{
	// The 50 s run with the over-rotating odometry: the filter is worst right after the turn,
	// before it has learnt the scale; the backward pass has learnt it by then.
	int better = 0;
	for (int seed : {1, 2, 3})
	{
		const auto r = localize(simulatedScenario(smallWithHeadingScaleError(0.2), seed), true);
		REQUIRE(r.apeRmse);
		REQUIRE(r.smoothedApeRmse);
		UNSCOPED_INFO("seed " << seed << ": filter " << *r.apeRmse << " m, smoother " << *r.smoothedApeRmse << " m");
		if (*r.smoothedApeRmse < *r.apeRmse) ++better;
	}
	CHECK(better == 3);
}
