// Bad inputs to `spf localize`: every one must end in a clear error naming the file (and the
// key or entry), a non-zero exit, and no crash.

#include <catch2/catch.hpp>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/serialization/CArchive.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "../support/Errors.h"
#include "../support/RunCli.h"
#include "SimulatedScenario.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/localization/LocalizationRun.h"
#include "libspf/obs/CObservationSemanticScan.h"

namespace fs = std::filesystem;
using namespace spf::test;

namespace
{
// `spf localize` on the small scenario, with the given overrides.
CliResult localize(const std::string& config, const std::string& map = "", const std::string& rawlog = "")
{
	const auto& s = smallScenario(1);
	const std::string out = scratchDir("bad-out");
	return runCli("localize -q --map " + (map.empty() ? s.map : map) + " --rawlog " + (rawlog.empty() ? s.rawlog : rawlog) +
		" --config " + config + " -o " + out + " --max-frames 20");
}

// A copy of cfg/camera.yaml with `edit` applied, written to a scratch file.
template <typename Edit>
std::string editedConfig(const std::string& name, Edit&& edit)
{
	YAML::Node cfg = YAML::LoadFile(sourcePath("cfg/camera.yaml"));
	edit(cfg);
	YAML::Emitter e;
	e << cfg;
	const std::string path = scratchDir("cfg-" + name) + "/" + name + ".yaml";
	writeFile(path, e.c_str());
	return path;
}

void requireCleanError(const CliResult& r, const std::vector<std::string>& mustContain)
{
	INFO(r.output);
	CHECK(r.exitCode == 1);	 // main's error path, not a crash (signal) or success
	CHECK(contains(r.output, "error: "));
	for (const auto& part : mustContain) CHECK(contains(r.output, part));
	CHECK_FALSE(contains(r.output, "terminate called"));
}

// The simulated rawlog rewritten without some observations.
template <typename Keep>
std::string filteredRawlog(const std::string& name, Keep&& keep)
{
	const std::string path = scratchDir("rawlog-" + name) + "/" + name + ".rawlog";
	mrpt::io::CFileGZOutputStream out(path);
	auto arch = mrpt::serialization::archiveFrom(out);
	spf::RawlogFrameReader reader(smallScenario(1).rawlog);
	spf::RawlogFrame f;
	while (reader.next(f))
		for (const mrpt::obs::CObservation::Ptr& o : std::initializer_list<mrpt::obs::CObservation::Ptr>{
				 f.scan, f.odometry, f.gps, f.camera})
			if (o && keep(*o)) arch << *o;
	return path;
}
}  // namespace

TEST_CASE("localize: missing, unreadable and malformed config files", "[localization]")
{
	SECTION("missing")
	{
		const std::string path = scratchDir("cfg-missing") + "/nope.yaml";
		requireCleanError(localize(path), {path, "not found"});
	}
	SECTION("a directory instead of a file")
	{
		const std::string dir = scratchDir("cfg-dir");
		requireCleanError(localize(dir), {dir});
	}
	SECTION("malformed YAML")
	{
		const std::string path = scratchDir("cfg-malformed") + "/bad.yaml";
		writeFile(path, "frontend:\n  type: camera\n  masks: {source: rawlog\nfilter: [\n");
		requireCleanError(localize(path), {path, "invalid YAML"});
	}
	SECTION("not a mapping")
	{
		const std::string path = scratchDir("cfg-list") + "/list.yaml";
		writeFile(path, "- a\n- b\n");
		requireCleanError(localize(path), {path, "mapping"});
	}
	SECTION("empty file")
	{
		const std::string path = scratchDir("cfg-empty") + "/empty.yaml";
		writeFile(path, "");
		requireCleanError(localize(path), {path});
	}
	SECTION("no frontend section")
	{
		const auto path = editedConfig("nofrontend", [](YAML::Node& c) { c.remove("frontend"); });
		requireCleanError(localize(path), {path, "frontend"});
	}
}

TEST_CASE("localize: an unknown key in any section is an error naming it", "[localization]")
{
	// (section path, misspelt key) for every section of the config.
	const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
		{{"filter"}, "particles_maxx"},
		{{"motion"}, "a5"},
		{{"init"}, "sigma"},
		{{"aliasing"}, "fractionn"},
		{{"recovery"}, "treshold"},
		{{"likelihood"}, "sigma_ob"},
		{{"frontend"}, "holds"},
		{{"frontend", "labelling"}, "semanticRadious"},
		{{"frontend", "masks"}, "sorce"},
		{{"frontend", "projection"}, "depthPercentil"},
	};
	for (const auto& [sectionPath, key] : cases)
	{
		const std::string name = sectionPath.back() + "-" + key;
		DYNAMIC_SECTION(name)
		{
			const auto path = editedConfig(name, [&, &sectionPath = sectionPath, &key = key](YAML::Node& c) {
				if (sectionPath.size() == 1) c[sectionPath[0]][key] = 1;
				else c[sectionPath[0]][sectionPath[1]][key] = 1;
			});
			requireCleanError(localize(path), {path, key});
		}
	}
}

TEST_CASE("localize: the LiDAR front-end's sections reject unknown keys too", "[localization]")
{
	for (const std::string section : {"detector", "labelling", "map_classifier"})
	{
		DYNAMIC_SECTION(section)
		{
			YAML::Node cfg = YAML::LoadFile(sourcePath("cfg/riseholme.yaml"));
			cfg["frontend"][section]["noSuchKey"] = 1;
			YAML::Emitter e;
			e << cfg;
			const std::string path = scratchDir("cfg-lidar-" + section) + "/lidar.yaml";
			writeFile(path, e.c_str());
			requireCleanError(localize(path), {path, "noSuchKey"});
		}
	}
}

TEST_CASE("localize: bad values are errors naming the key", "[localization]")
{
	struct Case
	{
		std::string name, section, key, value, mustContain;
	};
	const std::vector<Case> cases = {
		{"particles-not-a-number", "filter", "particles_max", "many", "particles_max"},
		{"particles-min-above-max", "filter", "particles_min", "900", "particles_min"},
		{"unknown-algorithm", "filter", "algorithm", "pfMagic", "pfMagic"},
		{"unknown-resampling", "filter", "resampling", "prMagic", "prMagic"},
		{"motion-not-a-number", "motion", "a1", "x", "a1"},
		{"odometry-scale-zero", "motion", "odometry_scale", "0", "motion.odometry_scale"},
		{"init-particles-zero", "init", "particles", "0", "init.particles"},
		{"aliasing-fraction", "aliasing", "fraction", "0.9", "aliasing.fraction"},
		{"recovery-fraction", "recovery", "fraction", "2", "recovery.fraction"},
		{"recovery-enabled-not-bool", "recovery", "enabled", "perhaps", "recovery.enabled"},
		{"sigma-negative", "likelihood", "sigma_obs", "-1", "sigma_obs"},
		{"alpha-clamp-inverted", "likelihood", "alpha_min", "0.99", "alpha"},
	};
	for (const auto& c : cases)
	{
		DYNAMIC_SECTION(c.name)
		{
			const auto path =
				editedConfig(c.name, [&](YAML::Node& cfg) { cfg[c.section][c.key] = YAML::Load(c.value); });
			requireCleanError(localize(path), {path, c.mustContain});
		}
	}
	SECTION("unknown front-end type")
	{
		const auto path = editedConfig("frontend-type", [](YAML::Node& cfg) { cfg["frontend"]["type"] = "sonar"; });
		requireCleanError(localize(path), {path, "sonar"});
	}
	SECTION("a section that is not a mapping")
	{
		const auto path = editedConfig("filter-scalar", [](YAML::Node& cfg) { cfg["filter"] = 3; });
		requireCleanError(localize(path), {path, "filter"});
	}
}

TEST_CASE("localize: missing or unreadable map", "[localization]")
{
	SECTION("missing")
	{
		const std::string path = scratchDir("map-missing") + "/nope.spfmap";
		requireCleanError(localize(sourcePath("cfg/camera.yaml"), path), {path});
	}
	SECTION("not a map")
	{
		const std::string path = scratchDir("map-garbage") + "/garbage.spfmap";
		writeFile(path, "this is not a map\n");
		requireCleanError(localize(sourcePath("cfg/camera.yaml"), path), {path});
	}
}

TEST_CASE("localize: missing, truncated and empty rawlogs", "[localization]")
{
	const std::string cfg = sourcePath("cfg/camera.yaml");
	SECTION("missing")
	{
		const std::string path = scratchDir("rawlog-missing") + "/nope.rawlog";
		requireCleanError(localize(cfg, "", path), {path, "cannot open"});
	}
	SECTION("cut in the middle of the file")
	{
		// The simulated rawlog is gzip-compressed; cut the decompressed stream in the middle
		// (inside an object) and store it plain, so that the cut is in the serialized data.
		mrpt::io::CFileGZInputStream in(smallScenario(1).rawlog);
		std::string all;
		char buf[65536];
		for (std::size_t n; (n = in.Read(buf, sizeof(buf))) > 0;) all.append(buf, n);
		REQUIRE(all.size() > 1000);
		const std::string path = scratchDir("rawlog-cut") + "/cut.rawlog";
		writeFile(path, all.substr(0, all.size() / 2 + 7));
		auto r = runCli("localize -q --map " + smallScenario(1).map + " --rawlog " + path + " --config " + cfg + " -o " +
			scratchDir("cut-out"));
		requireCleanError(r, {path, "truncated"});
	}
	SECTION("gzip file cut in the middle")
	{
		const std::string all = readFile(smallScenario(1).rawlog);
		const std::string path = scratchDir("rawlog-cutgz") + "/cut.rawlog";
		writeFile(path, all.substr(0, all.size() / 2));
		auto r = runCli("localize -q --map " + smallScenario(1).map + " --rawlog " + path + " --config " + cfg + " -o " +
			scratchDir("cutgz-out"));
		requireCleanError(r, {path});
	}
	SECTION("empty")
	{
		const std::string path = scratchDir("rawlog-empty") + "/empty.rawlog";
		writeFile(path, "");
		requireCleanError(localize(cfg, "", path), {path});
	}
}

TEST_CASE("localize: a rawlog without GPS cannot initialise the filter", "[localization]")
{
	const std::string path =
		filteredRawlog("nogps", [](const mrpt::obs::CObservation& o) { return !dynamic_cast<const mrpt::obs::CObservationGPS*>(&o); });
	requireCleanError(localize(sourcePath("cfg/camera.yaml"), "", path), {path, "GPS"});
}

TEST_CASE("localize: a rawlog with an unregistered class names the file and the entry", "[localization]")
{
	// A rawlog whose third object is of a class no library registers: serialize a semantic
	// scan, then rename its class in the stream (same length, so the stream stays valid).
	const std::string dir = scratchDir("rawlog-unregistered");
	const std::string path = dir + "/unregistered.rawlog";
	{
		mrpt::io::CFileOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		spf::RawlogFrameReader reader(smallScenario(1).rawlog);
		spf::RawlogFrame f;
		REQUIRE(reader.next(f));
		arch << *f.scan << *f.odometry;
		arch << *spf::CObservationSemanticScan::Create();
	}
	std::string bytes = readFile(path);
	const std::string from = "spf::CObservationSemanticScan", to = "spf::CObservationSemanticXxxx";
	const auto at = bytes.find(from);
	REQUIRE(at != std::string::npos);
	bytes.replace(at, from.size(), to);
	writeFile(path, bytes);
	const auto r = localize(sourcePath("cfg/camera.yaml"), "", path);
	requireCleanError(r, {path, "entry 2"});
}

TEST_CASE("runLocalization throws spf::Error for a missing config (library call)", "[localization]")
{
	spf::LocalizationRunSetup setup;
	setup.mapPath = smallScenario(1).map;
	setup.rawlogPath = smallScenario(1).rawlog;
	setup.configPath = scratchDir("lib-missing") + "/none.yaml";
	const std::string msg = errorOf([&] { spf::runLocalization(setup); });
	CHECK(contains(msg, setup.configPath));
}
