#pragma once
// Helpers of the end-to-end simulator tests: run the `spf` CLI, read files and rawlogs.


#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/RawlogContents.h"
#include "tests/support/TempPath.h"

namespace spf::sim::test
{
inline std::string readFile(const std::filesystem::path& p)
{
	std::ifstream in(p, std::ios::binary);
	return std::string(std::istreambuf_iterator<char>(in), {});
}

/** Runs `spf ARGS`, output to `log`; returns the exit status. */
inline int runCli(const std::string& args, const std::string& log)
{
	const std::string cmd = std::string(SPF_CLI) + " " + args + " > " + log + " 2>&1";
	return std::system(cmd.c_str());
}

/** Writes a scenario YAML into the process scratch directory test-sim/NAME.yaml; its path. */
inline std::string writeScenario(const std::string& name, const std::string& yaml)
{
	namespace fs = std::filesystem;
	const fs::path dir = spf::test::scratchDir() / "test-sim";
	fs::create_directories(dir);
	const fs::path path = dir / (name + ".yaml");
	std::ofstream(path) << yaml;
	return path.string();
}

/** A `layout:` line naming a layout of cfg/sim (scenario files outside cfg/sim need it absolute). */
inline std::string layoutLine(const std::string& layoutFile)
{
	return "layout: " + std::string(SPF_SOURCE_DIR) + "/cfg/sim/" + layoutFile + "\n";
}

/** `spf simulate` of a cfg/sim scenario into the process scratch directory test-sim/NAME (REQUIREs success). */
inline std::filesystem::path simulate(
	const std::string& name, const std::string& scenario, int seed, const std::string& extra = "")
{
	namespace fs = std::filesystem;
	const fs::path out = spf::test::scratchDir() / "test-sim" / name;
	fs::remove_all(out);
	fs::create_directories(out.parent_path());
	const std::string sc = scenario.find('/') == std::string::npos ? std::string(SPF_SOURCE_DIR) + "/cfg/sim/" + scenario : scenario;
	const std::string log = out.string() + ".log";
	const int rc = runCli("simulate --scenario " + sc + " -o " + out.string() + " --seed " + std::to_string(seed) + " " + extra, log);
	INFO(readFile(log));
	REQUIRE(rc == 0);
	return out;
}

/** Every observation of a rawlog, read with MRPT's CRawlog reader (either layout). */
inline std::vector<mrpt::obs::CObservation::Ptr> readRawlog(const std::string& path)
{
	return spf::test::readRawlogObservations(path);
}
}  // namespace spf::sim::test
