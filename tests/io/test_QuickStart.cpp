// The README's quick start for one's own vineyard (survey -> map -> bag -> localise -> eval),
// run as written on generated data: a simulated vineyard's survey among other farm features,
// and the simulated recording written as a ROS 2 bag with rosbags (RTK topic + the
// simulator's degraded GPS as a second fix topic). The import is the simulator's rawlog bit
// for bit, so localising it gives the simulator's run: the same trajectory, byte for byte.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/sim/SimTestRun.h"
#include "tests/support/TempPath.h"

namespace fs = std::filesystem;
using spf::sim::test::readFile;

namespace
{
// The indented command lines between <!-- quickstart --> and <!-- /quickstart --> in README.md.
std::vector<std::string> quickStartCommands()
{
	const std::string readme = readFile(std::string(SPF_SOURCE_DIR) + "/README.md");
	const auto a = readme.find("<!-- quickstart -->"), b = readme.find("<!-- /quickstart -->");
	REQUIRE(a != std::string::npos);
	REQUIRE(b != std::string::npos);
	std::vector<std::string> out;
	std::istringstream in(readme.substr(a, b - a));
	for (std::string line; std::getline(in, line);)
		if (line.rfind("    ", 0) == 0) out.push_back(line.substr(4, line.find("  #") == std::string::npos ? std::string::npos : line.find("  #") - 4));
	return out;
}

int sh(const std::string& cmd, const fs::path& dir, const std::string& log)
{
	const int rc = std::system(("cd " + dir.string() + " && " + cmd + " >> " + log + " 2>&1").c_str());
	return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

double apeRmse(const fs::path& json) { return nlohmann::json::parse(readFile(json))["ape"]["translation_m"]["rmse"]; }
}  // namespace

TEST_CASE("README quick start: survey -> map -> bag -> localise -> eval on a simulated vineyard", "[io][bag][readme]")
{
	const auto commands = quickStartCommands();
	REQUIRE(commands.size() == 5);
	const fs::path sim = spf::sim::test::simulate("quickstart", "small.yaml", 5, "--dataset");
	const fs::path work = sim / "work";
	fs::create_directories(work / "build" / "apps");
	fs::create_symlink(SPF_CLI, work / "build" / "apps" / "spf");
	fs::create_symlink(fs::path(SPF_SOURCE_DIR) / "cfg", work / "cfg");
	const std::string log = (sim / "quickstart.log").string();

	// The farm's survey: the simulated vineyard's landmarks among points of interest, a block
	// polygon and a building (what the README's --where leaves out).
	{
		auto survey = nlohmann::json::parse(readFile(sim / "survey.geojson"));
		const auto p = survey["features"][0]["geometry"]["coordinates"];
		const double x = p[0], y = p[1], d = 0.0002;
		auto feature = [](nlohmann::json props, nlohmann::json geom) {
			return nlohmann::json{{"type", "Feature"}, {"properties", props}, {"geometry", geom}};
		};
		survey["features"].push_back(feature({{"feature_type", "entrance"}, {"feature_name", "gate"}},
											 {{"type", "Point"}, {"coordinates", {x - d, y - d}}}));
		survey["features"].push_back(feature(
			{{"feature_type", "block"}, {"feature_name", "B1"}},
			{{"type", "MultiPolygon"},
			 {"coordinates", {{{{x - d, y - d}, {x + d, y - d}, {x + d, y + d}, {x - d, y + d}, {x - d, y - d}}}}}}));
		survey["features"].push_back(feature(
			{{"feature_type", "building"}, {"feature_name", "shed"}},
			{{"type", "Polygon"},
			 {"coordinates", {{{x + d, y + d}, {x + 2 * d, y + d}, {x + 2 * d, y + 2 * d}, {x + d, y + d}}}}}));
		std::ofstream(work / "survey.geojson") << survey.dump(1);
	}
	// The bag: RTK on /gps/filtered, the simulator's degraded GPS (and its stated sigma) on /fix.
	const std::string import = readFile(sim / "dataset" / "IMPORT.txt");
	std::smatch m;
	REQUIRE(std::regex_search(import, m, std::regex("--lidar-pose (\\S+)")));
	const std::string lidarPose = m[1];
	const std::string writeBag = std::string(SPF_SOURCE_DIR) + "/.venv/bin/python3 " + SPF_SOURCE_DIR +
								 "/tools/rosbag/spf_bag.py from-dataset " + (sim / "dataset").string() +
								 " run.bag --format ros1 --lidar-pose " + lidarPose + " --camera " +
								 (sim / "dataset" / "camera.yaml").string() + " --gps-fixes " +
								 (sim / "dataset" / "noisy_gps.csv").string();
	INFO(readFile(log));
	REQUIRE(sh(writeBag, work, log) == 0);

	// The five commands, as the README writes them (the first, the build, is what CI runs
	// before the tests: scripts/test.sh calls scripts/build.sh).
	CHECK(commands[0].rfind("bash scripts/build.sh", 0) == 0);
	for (std::size_t i = 1; i < commands.size(); ++i)
	{
		INFO("README command " << i + 1 << ": " << commands[i] << "\n" << readFile(log));
		REQUIRE(sh(commands[i], work, log) == 0);
	}
	const std::string out = readFile(log);
	CHECK(out.find("skipped geometries") == std::string::npos);	 // the where filter left them out
	CHECK(out.find("where: \"feature_type IN ('vine', 'row_post')\" selected 27 of 30 features") != std::string::npos);
	CHECK(out.find("ground truth from /gps/filtered, the filter gets the recorded fixes of /fix") != std::string::npos);

	// The same localisation of the simulator's own rawlog: the same trajectory, the same APE
	// (both against the simulator's ground truth; the bag's gt.tum is the RTK antenna track).
	const std::string cli = SPF_CLI;
	REQUIRE(sh(cli + " eval --ref " + (sim / "ground_truth.tum").string() + " --est out/trajectory.tum --json bag-eval.json",
			   work, log) == 0);
	REQUIRE(sh(cli + " localize --map farm.spfmap --rawlog " + (sim / "run.rawlog").string() +
				   " --config cfg/lidar.yaml -o sim-out --seed 1",
			   work, log) == 0);
	REQUIRE(sh(cli + " eval --ref " + (sim / "ground_truth.tum").string() + " --est sim-out/trajectory.tum --json sim-eval.json",
			   work, log) == 0);
	REQUIRE(sh(cli + " eval --ref gt.tum --est " + (sim / "noisy_gps.tum").string() + " --json gps-eval.json", work, log) == 0);
	const double bagApe = apeRmse(work / "bag-eval.json"), simApe = apeRmse(work / "sim-eval.json"),
				 gpsApe = apeRmse(work / "gps-eval.json");
	INFO("APE rmse: bag " << bagApe << " m, simulator's rawlog " << simApe << " m, its GPS alone " << gpsApe << " m");
	// The poses byte for byte (the first line, a comment, names the rawlog).
	auto poses = [](const fs::path& tum) {
		const std::string text = readFile(tum);
		return text.substr(text.find('\n') + 1);
	};
	CHECK(poses(work / "out" / "trajectory.tum") == poses(work / "sim-out" / "trajectory.tum"));
	CHECK(bagApe == simApe);
	CHECK(bagApe < 0.6 * gpsApe);  // the filter does better than its GPS
}
