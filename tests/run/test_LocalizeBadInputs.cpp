// Bad inputs to `spf localize`: every one must end in a clear error naming the file (and the
// key or entry), a non-zero exit, and no crash.

#include <catch2/catch.hpp>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/serialization/CArchive.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <tuple>
#include <fstream>

#include "../support/Errors.h"
#include "../support/RunCli.h"
#include "SimulatedScenario.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/run/LocalizationRun.h"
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

// The whole of `rawlog` localised on the small scenario's map with cfg/camera.yaml into `out`.
CliResult localizeWhole(const std::string& rawlog, const std::string& out)
{
	return runCli("localize -q --map " + smallScenario(1).map + " --rawlog " + rawlog + " --config " +
		sourcePath("cfg/camera.yaml") + " -o " + out);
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
	// Each part of the "where" names one thing once: no section repeated, no internal section name.
	CHECK_FALSE(contains(r.output, "[options]"));
	for (const std::string section : {"filter", "motion", "gps", "hypotheses", "likelihood", "frontend"})
		CHECK_FALSE(contains(r.output, section + ": " + section + ":"));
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
		{{"filter"}, "particless"},
		{{"motion"}, "a5"},
		{{"gps"}, "bias_sigmaa"},
		{{"hypotheses"}, "fractionn"},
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
		{"particles-not-a-number", "filter", "particles", "many", "particles"},
		{"particles-negative", "filter", "particles", "-5", "particles"},
		{"particles-huge", "filter", "particles", "1e8", "particles"},
		{"init-particles-fractional", "filter", "init_particles", "100.5", "init_particles"},
		{"resample-ess-nan", "filter", "resample_ess", ".nan", "resample_ess"},
		{"motion-not-a-number", "motion", "translation_sigma_per_m", "x", "translation_sigma_per_m"},
		{"motion-negative", "motion", "rotation_sigma_per_rad", "-1", "rotation_sigma_per_rad"},
		{"scale-prior-outside", "motion", "rotation_scale_prior", "3", "rotation_scale_prior"},
		{"gps-tau-zero", "gps", "bias_tau_s", "0", "bias_tau_s"},
		{"gps-bias-nan", "gps", "bias_sigma", ".nan", "bias_sigma"},
		{"hypotheses-fraction", "hypotheses", "fraction", "0.9", "fraction"},
		{"hypotheses-fraction-nan", "hypotheses", "fraction", ".nan", "fraction"},
		{"hypotheses-not-bool", "hypotheses", "across_rows", "perhaps", "across_rows"},
		{"sigma-negative", "likelihood", "sigma_obs", "-1", "sigma_obs"},
		{"lambda-not-a-number", "likelihood", "lambda_h", "abc", "lambda_h: not a finite number"},
		{"gps-not-bool", "likelihood", "use_gps", "perhaps", "use_gps: not a boolean"},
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
	SECTION("a section that no longer exists (the old filter's keys)")
	{
		for (const std::string old : {"init", "aliasing", "recovery"})
		{
			const auto path = editedConfig("old-" + old, [&](YAML::Node& cfg) { cfg[old]["fraction"] = 0.1; });
			requireCleanError(localize(path), {path, old});
		}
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
		// --strict: an error naming the file and where it stopped.
		auto r = runCli("localize -q --strict --map " + smallScenario(1).map + " --rawlog " + path + " --config " + cfg +
			" -o " + scratchDir("cut-out"));
		requireCleanError(r, {path, "rawlog truncated", "complete frames"});
		// Otherwise the frames before the cut are localised, with a warning on stderr and in
		// summary.json.
		const std::string out = scratchDir("cut-out-warn");
		r = runCli("localize -q --map " + smallScenario(1).map + " --rawlog " + path + " --config " + cfg + " -o " + out);
		INFO(r.output);
		CHECK(r.exitCode == 0);
		CHECK(contains(r.output, "warning: " + path + ": rawlog truncated"));
		const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
		CHECK(summary["rawlog_integrity"]["truncated"] == true);
		CHECK(summary["rawlog_integrity"]["frames_read"].get<int>() > 0);
		CHECK(contains(summary["rawlog_integrity"]["warnings"][0].get<std::string>(), "rawlog truncated"));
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

TEST_CASE("localize: every numeric option refuses NaN, inf and values outside its range", "[localization]")
{
	// (section, key, a value outside the stated range): NaN for every one, and the out-of-range
	// value that was accepted before.
	const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
		{"filter", "particles", "5"}, {"filter", "init_particles", "1e7"}, {"filter", "init_sigma_scale", "0"},
		{"filter", "resample_ess", "2"}, {"filter", "update_min_d", "-1"}, {"filter", "update_min_a_deg", "400"},
		{"motion", "translation_sigma_per_m", "-1"}, {"motion", "lateral_sigma_per_m", "1"},
		{"motion", "translation_sigma_min", "0"}, {"motion", "rotation_sigma_per_rad", "-1"},
		{"motion", "rotation_sigma_per_sqrt_m_deg", "90"}, {"motion", "rotation_sigma_min_deg", "0"},
		{"motion", "rotation_scale_prior", "3"}, {"motion", "rotation_scale_prior_sigma", "2"},
		{"motion", "rotation_scale_walk", "-1"}, {"motion", "rotation_scale_min", "0"},
		{"motion", "translation_scale_prior_sigma", "0.5"}, {"motion", "translation_scale_walk", "-1"},
		{"gps", "white_sigma", "1e300"}, {"gps", "bias_sigma", "-1"}, {"gps", "bias_tau_s", "0"},
		{"gps", "outlier_sigmas", "1"}, {"gps", "uere_m", "0"}, {"hypotheses", "fraction", "-0.1"},
		{"likelihood", "gps_sigma", "nan"}, {"likelihood", "sigma_obs", "inf"},
	};

	std::size_t index = 0;
	for (const auto& [section, key, bad] : cases)
		for (const std::string& value : {std::string(".nan"), bad})
		{
			// The file's name must not contain the key: the error has to name it.
			const std::string name = "numeric-" + std::to_string(index++);
			DYNAMIC_SECTION(section + "." + key + " = " + value)
			{
				const auto path = editedConfig(name, [&, &section = section, &key = key](YAML::Node& cfg) {
					cfg[section][key] = YAML::Load(value);
				});
				requireCleanError(localize(path), {path, key});
			}
		}
}

TEST_CASE("localize: an unknown top-level key is an error naming it", "[localization]")
{
	const auto path = editedConfig("toplevel-foo", [](YAML::Node& cfg) { cfg["foo"] = 1; });
	requireCleanError(localize(path), {path, "unknown top-level key 'foo'"});
}

namespace
{
// The small scenario rewritten with edits: editOdometry(k, odometry) and editGps(k, gps) may
// change the observation of frame k and return whether they did; the counts of edits.
template <typename EditOdometry, typename EditGps>
std::pair<std::size_t, std::size_t> editedScenario(const std::string& path, EditOdometry&& editOdometry, EditGps&& editGps)
{
	std::size_t odometry = 0, gps = 0;
	mrpt::io::CFileGZOutputStream out(path);
	auto arch = mrpt::serialization::archiveFrom(out);
	spf::RawlogFrameReader reader(smallScenario(1).rawlog);
	spf::RawlogFrame f;
	for (std::size_t k = 0; reader.next(f); ++k)
	{
		if (f.scan) arch << *f.scan;
		if (f.odometry)
		{
			auto o = *f.odometry;
			odometry += editOdometry(k, o) ? 1 : 0;
			arch << o;
		}
		if (f.gps)
		{
			auto g = *f.gps;
			gps += editGps(k, g) ? 1 : 0;
			arch << g;
		}
		if (f.camera) arch << *f.camera;
	}
	return {odometry, gps};
}
bool unchanged(std::size_t, const mrpt::obs::CObservation&) { return false; }
}  // namespace

TEST_CASE("localize: non-finite odometry and GPS are dropped per observation and counted", "[localization]")
{
	// The small scenario with every 5th odometry set to NaN and every 7th fix to an infinite
	// latitude (as a corrupt or badly converted recording has them).
	const std::string path = scratchDir("rawlog-nonfinite") + "/nonfinite.rawlog";
	const auto [odometry, gps] = editedScenario(
		path,
		[](std::size_t k, mrpt::obs::CObservationOdometry& o) {
			if (k % 5 != 4) return false;
			o.odometry.x(std::numeric_limits<double>::quiet_NaN());
			return true;
		},
		[](std::size_t k, mrpt::obs::CObservationGPS& g) {
			if (k % 7 != 6 || !g.hasMsgClass<mrpt::obs::gnss::Message_NMEA_GGA>()) return false;
			auto gga = g.getMsgByClass<mrpt::obs::gnss::Message_NMEA_GGA>();
			gga.fields.latitude_degrees = std::numeric_limits<double>::infinity();
			g.setMsg(gga);
			return true;
		});
	REQUIRE(odometry > 0);
	REQUIRE(gps > 0);
	const std::string out = scratchDir("nonfinite-out");
	const auto r = localizeWhole(path, out);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	CHECK(contains(r.output, "warning: " + path + ": rejected"));
	const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
	CHECK(summary["rawlog_integrity"]["rejected_odometry"] == odometry);
	CHECK(summary["rawlog_integrity"]["rejected_gps"] == gps);
	// Nothing non-finite reaches the trajectory.
	for (const auto& p : spf::readTum(out + "/trajectory.tum")) CHECK(std::isfinite(p.x + p.y));
}

namespace
{
// The small scenario with the GPS fixes of the frames `move` selects shifted 53 degrees south
// (5893 km from the map: a rawlog recorded elsewhere, or the wrong map); their count.
template <typename Move>
std::size_t rawlogWithFarFixes(const std::string& path, Move&& move)
{
	return editedScenario(path, unchanged, [&](std::size_t k, mrpt::obs::CObservationGPS& g) {
		if (!move(k)) return false;
		auto gga = g.getMsgByClass<mrpt::obs::gnss::Message_NMEA_GGA>();
		gga.fields.latitude_degrees -= 53;
		g.setMsg(gga);
		if (g.hasMsgClass<mrpt::obs::gnss::Message_NV_OEM6_BESTPOS>())
		{
			auto best = g.getMsgByClass<mrpt::obs::gnss::Message_NV_OEM6_BESTPOS>();
			best.fields.lat -= 53;
			g.setMsg(best);
		}
		return true;
	}).second;
}
}  // namespace

TEST_CASE("localize: GPS fixes thousands of km from the map are rejected per observation and counted", "[localization]")
{
	const std::string dir = scratchDir("rawlog-far-gps");
	const std::string some = dir + "/some_far.rawlog";
	const auto moved = rawlogWithFarFixes(some, [](std::size_t k) { return k % 4 == 3; });
	REQUIRE(moved > 0);
	const std::string out = scratchDir("far-gps-out");
	const auto r = localizeWhole(some, out);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	// The warning names the first one: its entry, position and distance.
	CHECK(contains(r.output, "warning: " + some + ": rejected 0 odometry and " + std::to_string(moved) + " GPS"));
	CHECK(contains(r.output, "km from the map's origin, more than 1 km outside the map's extent"));
	const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
	CHECK(summary["rawlog_integrity"]["rejected_gps"] == moved);

	// Every fix far away: nothing to initialise the filter with, and the error says why.
	const std::string all = dir + "/all_far.rawlog";
	REQUIRE(rawlogWithFarFixes(all, [](std::size_t) { return true; }) > 0);
	const auto none = localizeWhole(all, scratchDir("far-gps-out-all"));
	requireCleanError(none, {all, "every GPS fix of the rawlog was rejected", "km outside the map's extent"});
}

TEST_CASE("localize: a beam count far beyond the file is an error, not a crash or 24 GB", "[localization]")
{
	// The first scan's beam count set to 0x40000000 in a plain copy of the small scenario.
	mrpt::io::CFileGZInputStream in(smallScenario(1).rawlog);
	std::string all;
	char buf[65536];
	for (std::size_t n; (n = in.Read(buf, sizeof(buf))) > 0;) all.append(buf, n);
	const auto scan = all.find("\xA2mrpt::obs::CObservation2DRangeScan\x07");
	REQUIRE(scan != std::string::npos);
	const std::uint32_t n = 0x40000000u;
	std::memcpy(&all[scan + 164], &n, 4);
	const std::string path = scratchDir("rawlog-beams") + "/beams.rawlog";
	writeFile(path, all);
	requireCleanError(localize(sourcePath("cfg/camera.yaml"), "", path), {path, "beam count 1073741824"});
}

TEST_CASE("localize: an output directory that cannot be created is an error before any work", "[localization]")
{
	const std::string file = scratchDir("out-blocked") + "/a-file";
	writeFile(file, "x");
	const auto& s = smallScenario(1);
	const auto r = runCli("localize -q --map " + s.map + " --rawlog " + s.rawlog + " --config " +
		sourcePath("cfg/camera.yaml") + " -o " + file + "/out");
	requireCleanError(r, {file + "/out", "output directory"});
}
