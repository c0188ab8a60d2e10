#include <catch2/catch.hpp>

#include <filesystem>

#include "libspf/sim/Scenario.h"
#include "libspf/sim/Site.h"
#include "libspf/sim/SurveySite.h"

using namespace spf::sim;
namespace fs = std::filesystem;

namespace
{
Scenario scenario(const std::string& name)
{
	return loadScenario(std::string(SPF_SOURCE_DIR) + "/cfg/sim/" + name + ".yaml");
}
}  // namespace

TEST_CASE("cfg/sim: every scenario and layout loads and names an existing layout", "[sim]")
{
	int scenarios = 0;
	for (const auto& e : fs::directory_iterator(fs::path(SPF_SOURCE_DIR) / "cfg" / "sim"))
	{
		if (e.path().extension() != ".yaml") continue;
		INFO(e.path().string());
		if (e.path().filename().string().rfind("layout-", 0) == 0)
		{
			CHECK_NOTHROW(loadLayoutParams(e.path().string()));
			continue;
		}
		const Scenario sc = loadScenario(e.path().string());
		REQUIRE_FALSE(sc.layoutFile.empty());
		CHECK(fs::exists(sc.layoutFile));
		if (isLayoutFile(sc.layoutFile))
			CHECK_NOTHROW(loadLayoutParams(sc.layoutFile));
		else  // a survey as the world
			CHECK(siteFromSurvey(sc.layoutFile, "").landmarks.size() > 0);
		if (!sc.trajectory.route.empty()) CHECK(fs::exists(sc.trajectory.route));
		++scenarios;
	}
	CHECK(scenarios >= 9);
}

TEST_CASE("cfg/sim: the paper-like traverses and the stress scenarios are what they claim", "[sim]")
{
	const Scenario paper = scenario("paper"), reverse = scenario("paper-reverse");
	const LayoutParams layout = loadLayoutParams(paper.layoutFile);
	CHECK(layout.rows == 10);  // a 10-row vineyard
	CHECK_FALSE(paper.trajectory.reverse);
	CHECK(reverse.trajectory.reverse);
	CHECK(reverse.layoutFile == paper.layoutFile);
	CHECK(paper.trajectory.corridors == "inner");
	CHECK(reverse.trajectory.speed == paper.trajectory.speed);
	CHECK(paper.camera.enabled);
	CHECK(paper.lidar.beams == 1083);
	CHECK(paper.lidar.fovDeg == 360);

	// Wrong-row start: the GPS is offset by one row spacing across the rows from the start.
	const Scenario wrongRow = scenario("stress-wrong-row");
	REQUIRE(wrongRow.gps.offsets.size() == 1);
	CHECK(wrongRow.gps.offsets[0].start == 0);
	CHECK(std::abs(wrongRow.gps.offsets[0].across) == Approx(loadLayoutParams(wrongRow.layoutFile).rowSpacing));

	const Scenario outage = scenario("stress-gps-outage");
	REQUIRE(outage.gps.outages.size() == 1);
	CHECK(outage.gps.outages[0].duration == 60);

	const Scenario missed = scenario("stress-missed-detections");
	CHECK(missed.camera.missTrunk == 0.4);
	CHECK(missed.camera.missPole == 0.4);

	const Scenario removed = scenario("stress-landmarks-removed");
	CHECK(removed.survey.removeFraction == 0.3);

	const Scenario foliage = scenario("stress-heavy-foliage");
	CHECK(foliage.world.foliagePerM >= 5 * paper.world.foliagePerM);

	const Scenario kidnap = scenario("stress-kidnap");
	bool hasKidnap = false;
	for (const auto& e : kidnap.events) hasKidnap |= e.type == MotionEvent::Type::Kidnap;
	CHECK(hasKidnap);
}

TEST_CASE("cfg/sim: riseholme-lidar is the real traverse's vineyard and route, LiDAR-only with the gm GPS, and its twin reverses it", "[sim]")
{
	const Scenario fwd = scenario("riseholme-lidar"), rev = scenario("riseholme-lidar-reverse");
	CHECK(fs::path(fwd.layoutFile).filename() == "riseholme_poles_trunk.geojson");
	CHECK(fs::path(fwd.trajectory.route).filename() == "ground_truth.tum");
	CHECK(fs::path(fwd.trajectory.route).parent_path().filename() == "riseholme-run1");
	CHECK_FALSE(fwd.camera.enabled);
	CHECK(fwd.gps.model == "gm");
	CHECK(fwd.odometry.headingScaleError > 0.1);  // over-rotating turns
	CHECK_FALSE(fwd.trajectory.reverse);
	CHECK(rev.trajectory.reverse);
	// The twin differs in the direction only.
	CHECK(rev.layoutFile == fwd.layoutFile);
	CHECK(rev.trajectory.route == fwd.trajectory.route);
	CHECK(rev.odometry.headingScaleError == fwd.odometry.headingScaleError);
	CHECK(rev.world.foliagePerM == fwd.world.foliagePerM);
	CHECK(rev.lidar.x == fwd.lidar.x);
	CHECK(rev.survey.noiseSigma == fwd.survey.noiseSigma);
}

TEST_CASE("cfg/sim: paper-realistic is the paper-like traverse with riseholme-lidar's odometry, LiDAR, clutter and survey", "[sim]")
{
	const Scenario paper = scenario("paper"), real = scenario("riseholme-lidar");
	for (const std::string name : {"paper-realistic", "paper-realistic-reverse"})
	{
		INFO(name);
		const Scenario s = scenario(name);
		// The paper-like traverse: its layout, serpentine, camera and GPS.
		CHECK(s.layoutFile == paper.layoutFile);
		CHECK(s.trajectory.route.empty());
		CHECK(s.trajectory.reverse == (name == "paper-realistic-reverse"));
		CHECK(s.camera.enabled);
		CHECK(s.gps.model == paper.gps.model);
		// The real traverse's odometry, LiDAR, clutter and survey, as riseholme-lidar has them.
		const auto& o = s.odometry;
		const auto& r = real.odometry;
		CHECK(o.scaleError == r.scaleError);
		CHECK(o.slipSigma == r.slipSigma);
		CHECK(o.lateralSlipSigma == r.lateralSlipSigma);
		CHECK(o.headingDriftDegPerM == r.headingDriftDegPerM);
		CHECK(o.headingNoiseDegPerSqrtM == r.headingNoiseDegPerSqrtM);
		CHECK(o.headingScaleError == r.headingScaleError);
		CHECK(o.turnNoiseDegPerSqrtRad == r.turnNoiseDegPerSqrtRad);
		CHECK(s.lidar.x == real.lidar.x);
		CHECK(s.lidar.mountKnown == real.lidar.mountKnown);
		CHECK(s.lidar.rangeSigma == real.lidar.rangeSigma);
		CHECK(s.lidar.dropout == real.lidar.dropout);
		const auto& w = s.world;
		const auto& rw = real.world;
		CHECK(w.weedsPerM2 == rw.weedsPerM2);
		CHECK(w.foliagePerM == rw.foliagePerM);
		CHECK(w.foliageHalfWidth == rw.foliageHalfWidth);
		CHECK(w.foliageRadiusMin == rw.foliageRadiusMin);
		CHECK(w.foliageRadiusMax == rw.foliageRadiusMax);
		CHECK(w.headlandObjects == rw.headlandObjects);
		CHECK(w.headlandDepth == rw.headlandDepth);
		CHECK(w.missingVines == rw.missingVines);
		CHECK(s.survey.noiseSigma == real.survey.noiseSigma);
	}
}
