#include <catch2/catch.hpp>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "SimTestRun.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/map/SurveyConfig.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/SameObservations.h"
#include "tests/support/TempPath.h"

namespace fs = std::filesystem;
using namespace spf::sim::test;

namespace
{
std::string importCommand(const fs::path& dataset)
{
	// The command the simulator writes into the dataset, without its "spf " and output names.
	std::istringstream in(readFile(dataset / "IMPORT.txt"));
	std::string line;
	while (std::getline(in, line))
		if (line.rfind("spf import ", 0) == 0) return line.substr(4);
	return "";
}
}  // namespace

TEST_CASE("spf simulate --dataset: the flat folder imports with spf import to the same observations", "[sim]")
{
	const fs::path out = simulate("import", "small.yaml", 5, "--dataset");
	const fs::path ds = out / "dataset";
	const std::string cmd = importCommand(ds);
	REQUIRE_FALSE(cmd.empty());
	const std::string log = (out / "import.log").string();
	// IMPORT.txt's command runs in the output folder.
	const int rc = std::system(("cd " + out.string() + " && " + SPF_CLI + " " + cmd + " > " + log + " 2>&1").c_str());
	INFO(readFile(log));
	REQUIRE(rc == 0);

	auto sim = spf::test::byLabel(readRawlog((out / "run.rawlog").string()));
	auto imp = spf::test::byLabel(readRawlog((out / "imported.rawlog").string()));
	REQUIRE(imp["GPS"].size() == sim["LIDAR"].size());	// the importer gives every frame a fix
	REQUIRE(sim["CAMERA"].size() > 10);
	// Exactly (==) the simulator's observations; the GPS is the dataset's RTK (no --gps-noise).
	spf::test::checkSameSensorObservations(sim, imp, {false, false});
	// The folder keeps the instance ids too (label names "<class>/<id>").
	for (std::size_t i = 0; i < sim["CAMERA"].size(); ++i)
		CHECK(dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*sim["CAMERA"][i]).pixelLabels->pixelLabelNames ==
			  dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*imp["CAMERA"][i]).pixelLabels->pixelLabelNames);

	// The imported RTK track (the dataset's true antenna positions) is the ground truth.
	const auto gt = spf::readTum((out / "ground_truth.tum").string());
	const auto igt = spf::readTum((out / "imported_gt.tum").string());
	REQUIRE(gt.size() == igt.size());
	for (std::size_t i = 0; i < gt.size(); ++i)
	{
		CHECK(std::abs(gt[i].t - igt[i].t) < 2e-6);
		CHECK(std::hypot(gt[i].x - igt[i].x, gt[i].y - igt[i].y) < 1e-3);
	}
}

TEST_CASE("spf simulate: survey.geojson builds into a map in the frame of the ground truth", "[sim]")
{
	const std::string scenario = writeScenario(
		"removed", layoutLine("layout-riseholme.yaml") +
			"trajectory: {max_duration: 5}\ncamera: {enabled: false}\n"
			"survey: {remove_fraction: 0.3, remove_middle_only: true}\n");
	const fs::path out = simulate("removed", scenario, 2);
	const spf::MapGeometry map = spf::buildMapFromSurvey((out / "survey.geojson").string(), spf::SurveyConfig{});
	CHECK(map.landmarks.size() == 112);	 // 160 - 30 %
	CHECK(map.rowNames.size() == 10);
	// world.csv holds the true landmarks in the ground-truth frame: every map landmark is one.
	std::map<std::string, std::pair<double, double>> truth;
	std::istringstream in(readFile(out / "world.csv"));
	std::string line;
	std::getline(in, line);
	while (std::getline(in, line))
	{
		std::vector<std::string> f;
		std::stringstream ss(line);
		std::string item;
		while (std::getline(ss, item, ',')) f.push_back(item);
		if (f.size() == 7 && (f[0] == "trunk" || f[0] == "pole" || f[0] == "missing"))
			truth[f[6]] = {std::stod(f[1]), std::stod(f[2])};
	}
	REQUIRE(truth.size() == 160);
	for (const auto& lm : map.landmarks)
	{
		INFO(lm.id);
		REQUIRE(truth.count(lm.id));
		CHECK(std::hypot(lm.x - truth[lm.id].first, lm.y - truth[lm.id].second) < 1e-3);
	}
	// The ground truth starts in the first corridor of that map, on its centre line between
	// rows row_1 and row_2 (straight rows 2.5 m apart): 1.25 m from each row line, between them.
	const auto gt = spf::readTum((out / "ground_truth.tum").string());
	REQUIRE(gt.size() > 10);
	struct Line
	{
		double x0, y0, ux, uy;	// a point and the unit direction
		double signedDistance(double x, double y) const { return (x - x0) * uy - (y - y0) * ux; }
	};
	auto rowLine = [&](const std::string& name) {
		const auto it = std::find(map.rowNames.begin(), map.rowNames.end(), name);
		REQUIRE(it != map.rowNames.end());
		const int row = static_cast<int>(it - map.rowNames.begin());
		std::vector<const spf::Landmark*> lms;
		for (const auto& lm : map.landmarks)
			if (lm.row == row) lms.push_back(&lm);
		REQUIRE(lms.size() >= 2);
		// The row's end posts (kept by remove_middle_only): the two landmarks farthest apart.
		const spf::Landmark *a = lms[0], *b = lms[1];
		for (const auto* p : lms)
			for (const auto* q : lms)
				if (std::hypot(p->x - q->x, p->y - q->y) > std::hypot(a->x - b->x, a->y - b->y)) a = p, b = q;
		const double len = std::hypot(b->x - a->x, b->y - a->y);
		return Line{a->x, a->y, (b->x - a->x) / len, (b->y - a->y) / len};
	};
	const Line r1 = rowLine("row_1"), r2 = rowLine("row_2");
	for (const auto& p : gt)
	{
		const double d1 = r1.signedDistance(p.x, p.y), d2 = r2.signedDistance(p.x, p.y);
		CHECK(std::abs(d1) == Approx(1.25).margin(1e-3));
		CHECK(std::abs(d2) == Approx(1.25).margin(1e-3));
		CHECK(d1 * d2 < 0);	 // between the two rows
	}
	CHECK(readFile(out / "ground_truth.tum").find("the default map of survey.geojson") != std::string::npos);
}

TEST_CASE("spf simulate --survey: a world from a real survey", "[sim]")
{
	const std::string scenario = writeScenario("survey-world", "trajectory: {max_duration: 20}\ncamera: {enabled: false}\n");
	const std::string survey = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
	if (!fs::exists(survey)) FAIL("the Riseholme survey is missing: " << survey);
	const fs::path out = simulate("survey-world", scenario, 1, "--survey " + survey);
	const std::string summary = readFile(out / "summary.json");
	CHECK(summary.find("\"landmarks\": 160") != std::string::npos);
	CHECK(summary.find("\"corridors\": 9") != std::string::npos);
	// The simulated survey of the real survey's landmarks reproduces its map (same frame).
	const spf::MapGeometry real = spf::buildMapFromSurvey(survey, spf::SurveyConfig{});
	const spf::MapGeometry sim = spf::buildMapFromSurvey((out / "survey.geojson").string(), spf::SurveyConfig{});
	REQUIRE(sim.landmarks.size() == real.landmarks.size());
	CHECK(std::abs(sim.origin.latDeg() - real.origin.latDeg()) < 1e-8);
	CHECK(std::abs(sim.origin.lonDeg() - real.origin.lonDeg()) < 1e-8);
	int matched = 0;
	for (const auto& a : real.landmarks)
		for (const auto& b : sim.landmarks)
			if (std::hypot(a.x - b.x, a.y - b.y) < 1e-3 && a.cls == b.cls) ++matched;
	CHECK(matched == 160);
}
