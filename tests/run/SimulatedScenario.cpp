#include "SimulatedScenario.h"

#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../support/RunCli.h"
#include "tests/support/TempPath.h"

namespace fs = std::filesystem;

namespace spf::test
{
std::string scratchDir(const std::string& name)
{
	const fs::path dir =
		spf::test::scratchDir() / "test-localization" / (name + "-" + std::to_string(::getpid()));
	fs::remove_all(dir);
	fs::create_directories(dir);
	return dir.string();
}

std::string sourcePath(const std::string& relative) { return (fs::path(SPF_SOURCE_DIR) / relative).string(); }

std::string readFile(const std::string& path)
{
	std::ifstream in(path, std::ios::binary);
	std::ostringstream ss;
	ss << in.rdbuf();
	return ss.str();
}

void writeFile(const std::string& path, const std::string& text)
{
	std::ofstream(path, std::ios::binary) << text;
}

const SimulatedScenario& smallScenario(int seed) { return simulatedScenario(sourcePath("cfg/sim/small.yaml"), seed); }

const SimulatedScenario& simulatedScenario(const std::string& scenarioPath, int seed)
{
	static std::map<std::pair<std::string, int>, SimulatedScenario> cache;
	const auto key = std::make_pair(scenarioPath, seed);
	if (const auto it = cache.find(key); it != cache.end()) return it->second;

	SimulatedScenario s;
	s.dir = scratchDir("sim-" + fs::path(scenarioPath).stem().string() + "-" +
		std::to_string(std::hash<std::string>{}(scenarioPath) % 100000) + "-seed" + std::to_string(seed));
	const auto sim = runCli("simulate --layout " + sourcePath("cfg/sim/layout-small.yaml") + " --scenario " +
		scenarioPath + " -o " + s.dir + " --seed " + std::to_string(seed));
	INFO(sim.output);
	REQUIRE(sim.exitCode == 0);
	s.rawlog = s.dir + "/run.rawlog";
	s.groundTruth = s.dir + "/ground_truth.tum";
	s.map = s.dir + "/map.spfmap";
	const auto build = runCli("map build " + s.dir + "/survey.geojson -o " + s.map);
	INFO(build.output);
	REQUIRE(build.exitCode == 0);
	REQUIRE(fs::is_regular_file(s.rawlog));
	REQUIRE(fs::is_regular_file(s.groundTruth));
	REQUIRE(fs::is_regular_file(s.map));
	return cache.emplace(key, s).first->second;
}
}  // namespace spf::test
