#include <catch2/catch.hpp>

#include <filesystem>
#include <initializer_list>
#include <utility>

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

// Two parameter sets agree on these fields (a failure names the field).
template <typename T, typename V>
void checkSame(const T& a, const T& b, std::initializer_list<std::pair<const char*, V T::*>> fields)
{
	for (const auto& [name, field] : fields)
	{
		INFO(name);
		CHECK(a.*field == b.*field);
	}
}

// What riseholme-lidar models of the real traverse: the odometry's errors, the LiDAR (mount,
// noise, dropouts) and the clutter of the world.
void checkRealTraverseErrors(const Scenario& s, const Scenario& real)
{
	checkSame<OdometryParams, double>(s.odometry, real.odometry,
		{{"scale_error", &OdometryParams::scaleError}, {"slip_sigma", &OdometryParams::slipSigma},
			{"lateral_slip_sigma", &OdometryParams::lateralSlipSigma},
			{"heading_drift_deg_per_m", &OdometryParams::headingDriftDegPerM},
			{"heading_noise_deg_per_sqrt_m", &OdometryParams::headingNoiseDegPerSqrtM},
			{"heading_scale_error", &OdometryParams::headingScaleError},
			{"turn_noise_deg_per_sqrt_rad", &OdometryParams::turnNoiseDegPerSqrtRad}});
	checkSame<LidarParams, double>(s.lidar, real.lidar,
		{{"x", &LidarParams::x}, {"range_sigma", &LidarParams::rangeSigma}, {"dropout", &LidarParams::dropout}});
	CHECK(s.lidar.mountKnown == real.lidar.mountKnown);
	checkSame<WorldParams, double>(s.world, real.world,
		{{"weeds_per_m2", &WorldParams::weedsPerM2}, {"foliage_per_m", &WorldParams::foliagePerM},
			{"foliage_half_width", &WorldParams::foliageHalfWidth},
			{"foliage_radius min", &WorldParams::foliageRadiusMin},
			{"foliage_radius max", &WorldParams::foliageRadiusMax}, {"headland_depth", &WorldParams::headlandDepth},
			{"missing_vines", &WorldParams::missingVines}});
	CHECK(s.world.headlandObjects == real.world.headlandObjects);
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
	checkRealTraverseErrors(rev, fwd);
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
		checkRealTraverseErrors(s, real);
		CHECK(s.survey.noiseSigma == real.survey.noiseSigma);
	}
}
