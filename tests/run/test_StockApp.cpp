// The same map and likelihood in MRPT's stock `pf-localization` app (package mrpt-apps),
// loaded with LD_PRELOAD, on the semantic rawlog that `spf localize` exports. The app writes
// no trajectory: convergence is checked from its last particle dump against the ground truth.

#include <catch2/catch.hpp>
#include <mrpt/config/CConfigFile.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>

#include "libspf/obs/CObservationSemanticScan.h"

#include "../support/Errors.h"
#include "../support/RunCli.h"
#include "SimulatedScenario.h"
#include "libspf/core/YamlBase.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/localization/Localizer.h"

namespace fs = std::filesystem;
using namespace spf::test;

namespace
{
struct StockRun
{
	int exitCode = -1;
	std::string log;
	fs::path outDir;
};

struct ParticleDump
{
	int step = -1;
	std::size_t particles = 0;
	double x = 0, y = 0;  //!< weighted mean
	double spread = 0;	//!< weighted RMS distance of the particles from the mean [m]
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

// spf localize with both exports, on the first frames of the small scenario.
std::string exportStockRun(const std::string& dir, std::size_t frames)
{
	const auto& s = smallScenario(1);
	const auto r = runCli("localize -q --map " + s.map + " --rawlog " + s.rawlog + " --config " +
		sourcePath("cfg/camera.yaml") + " -o " + dir + " --seed 1 --max-frames " + std::to_string(frames) +
		" --export-semantic-rawlog " + dir + "/semantic.rawlog --export-pf-ini " + dir + "/pf.ini");
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	REQUIRE(fs::is_regular_file(dir + "/pf.ini"));
	REQUIRE(fs::is_regular_file(dir + "/semantic.rawlog"));
	return dir + "/pf.ini";
}

StockRun runStockApp(const std::string& ini, bool preload)
{
	StockRun r;
	r.outDir = fs::path(ini).parent_path() / "pf-localization-out";
	const std::string lib = fs::absolute(fs::path(SPF_BINARY_DIR) / "libspf" / "libspf.so").string();
	REQUIRE(fs::is_regular_file(lib));
	const std::string logPath = ini + (preload ? ".preload.log" : ".plain.log");
#ifdef SPF_SANITIZER_RUNTIME
	const std::string preloaded = std::string(SPF_SANITIZER_RUNTIME) + lib;  // the runtime first
#else
	const std::string preloaded = lib;
#endif
	const std::string cmd = (preload ? "LD_PRELOAD=" + quote(preloaded) + " " : std::string()) + "pf-localization " +
		quote(ini) + " </dev/null >" + quote(logPath) + " 2>&1";
	const int status = std::system(cmd.c_str());
	r.log = readFile(logPath);
	r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
	REQUIRE(r.exitCode != 127);	 // the app must be installed (scripts/setup.sh: mrpt-apps)
	return r;
}

// The particle dump with the highest step number under the app's output directory
// ("x y phi weight" per line), as its weighted mean.
std::optional<ParticleDump> lastParticleDump(const fs::path& outDir)
{
	if (!fs::is_directory(outDir)) return std::nullopt;
	const std::regex name(R"(particles_(\d+)\.txt)");
	fs::path best;
	int bestStep = -1;
	for (const auto& e : fs::recursive_directory_iterator(outDir))
	{
		std::smatch m;
		const std::string fn = e.path().filename().string();
		if (std::regex_match(fn, m, name) && std::stoi(m[1]) > bestStep)
		{
			bestStep = std::stoi(m[1]);
			best = e.path();
		}
	}
	if (bestStep < 0) return std::nullopt;
	std::ifstream in(best);
	std::vector<std::array<double, 4>> rows;
	for (std::string line; std::getline(in, line);)
	{
		if (line.empty() || line[0] == '%' || line[0] == '#') continue;
		std::istringstream ls(line);
		std::array<double, 4> v{};
		if (ls >> v[0] >> v[1] >> v[2] >> v[3]) rows.push_back(v);
	}
	if (rows.empty()) return std::nullopt;
	// The fourth column is the log-weight in MRPT 2.x dumps; normalise in log space.
	double maxW = -1e300;
	for (const auto& v : rows) maxW = std::max(maxW, v[3]);
	ParticleDump d;
	d.step = bestStep;
	d.particles = rows.size();
	double sw = 0;
	for (const auto& v : rows)
	{
		const double w = std::exp(v[3] - maxW);
		sw += w;
		d.x += w * v[0];
		d.y += w * v[1];
	}
	d.x /= sw;
	d.y /= sw;
	double s2 = 0;
	for (const auto& v : rows) s2 += std::exp(v[3] - maxW) * (std::pow(v[0] - d.x, 2) + std::pow(v[1] - d.y, 2));
	d.spread = std::sqrt(s2 / sw);
	return d;
}
}  // namespace

namespace
{
// The app appends "_<repetition>_<particles>" to logOutput_dir.
fs::path experimentDir(const fs::path& outDir)
{
	return fs::path(outDir.string() + "_000_0002000");
}

std::size_t statRows(const fs::path& dir)
{
	std::ifstream in(dir / "PF_stats.txt");
	std::size_t n = 0;
	for (std::string line; std::getline(in, line);)
		if (!line.empty() && line[0] != '%') ++n;
	return n;
}

spf::TumPose groundTruthAtStep(int step)
{
	// One ground-truth pose per frame, one app step per frame (the semantic rawlog holds
	// every frame, also those before the first fix).
	const auto gt = spf::readTum(smallScenario(1).groundTruth);
	REQUIRE(step < static_cast<int>(gt.size()));
	return gt[static_cast<std::size_t>(step)];
}

constexpr std::size_t kFrames = 40;	 // the first corridor: about 12 s
}  // namespace

// Measured (12 runs of the app on the same export; the app seeds its generator from the
// clock, so runs differ): error of the last dump (step 39) 0.01, 0.03, 0.03, 0.04, 0.04, 0.04,
// 0.05, 0.94, 2.49, 2.50, 2.51, 2.52 m, spread of the dump 0.04-0.06 m. The errors near 2.5 m
// are the neighbouring corridor: the stock app has neither the aliasing hypotheses nor the GPS
// bias model of `spf localize`. So "converged" here means: the cloud has collapsed (spread
// below 1 m; the uniform initial box has 3.3 m per axis), and the estimate is within 4 m of
// the truth (the box spans +-5.7 m), in 2 of 3 runs.
TEST_CASE("the stock pf-localization app runs our map and likelihood (LD_PRELOAD) and converges", "[localization]")
{
	const std::string dir = scratchDir("stock-app");
	const std::string ini = exportStockRun(dir, kFrames);
	const std::string iniText = readFile(ini);
	CHECK(contains(iniText, "[MetricMap_semanticWalls_00_creationOpts]"));
	CHECK(contains(iniText, "map_file=" + fs::absolute(smallScenario(1).map).string()));
	// The likelihood options are the config's (the map file holds none).
	spf::TLocalizerConfig config;
	config.loadFromYaml(spf::loadYamlWithBase(sourcePath("cfg/camera.yaml")), "cfg/camera.yaml");
	spf::TSemanticLikelihoodOptions fromIni;
	fromIni.loadFromConfigFile(mrpt::config::CConfigFile(ini), "MetricMap_semanticWalls_00_likelihoodOpts");
	CHECK(fromIni == config.likelihood);
	CHECK(fromIni.sigma_obs == 0.1);  // cfg/camera.yaml's value, not the default 0.05
	// Our filter's particle count and resampling rule, not MRPT's KLD sampling (which
	// resamples at every step, also on the GPS fixes of a standing robot).
	const mrpt::config::CConfigFile pf(ini);
	CHECK(pf.read_int("LocalizationExperiment", "particles_count", 0) == int(config.filter.init_particles));
	CHECK(pf.read_bool("PF_options", "adaptiveSampleSize", true) == false);
	CHECK(pf.read_string("PF_options", "resamplingMethod", "") == "prSystematic");
	CHECK(pf.read_double("PF_options", "BETA", 0) == config.filter.resample_ess);

	int converged = 0;
	for (int run = 0; run < 3; ++run)
	{
		fs::remove_all(experimentDir(fs::path(dir) / "pf-localization-out"));
		const StockRun r = runStockApp(ini, true);
		INFO("run " << run << "\n" << r.log.substr(r.log.size() > 3000 ? r.log.size() - 3000 : 0));
		REQUIRE(r.exitCode == 0);
		const fs::path exp = experimentDir(r.outDir);
		// One filter step per frame of the semantic rawlog: the app read every semantic scan.
		CHECK(statRows(exp) == kFrames);
		const auto dump = lastParticleDump(exp);
		REQUIRE(dump.has_value());
		CHECK(dump->step == static_cast<int>(kFrames) - 1);
		const auto gt = groundTruthAtStep(dump->step);
		const double error = std::hypot(dump->x - gt.x, dump->y - gt.y);
		UNSCOPED_INFO("run " << run << ": final error " << error << " m, spread " << dump->spread << " m");
		CHECK(dump->particles == config.filter.init_particles);
		if (error < 4.0 && dump->spread < 1.0) ++converged;
	}
	CHECK(converged >= 2);
}

TEST_CASE("without LD_PRELOAD the stock app exits 0 but localises nothing", "[localization]")
{
	const std::string dir = scratchDir("stock-app-plain");
	const std::string ini = exportStockRun(dir, kFrames);
	const StockRun r = runStockApp(ini, false);
	INFO(r.log.substr(r.log.size() > 3000 ? r.log.size() - 3000 : 0));
	// The documented trap: exit code 0 although it could not read a single semantic scan.
	CHECK(r.exitCode == 0);
	const fs::path exp = experimentDir(r.outDir);
	CHECK(statRows(exp) == 0);	// no filter step at all
	CHECK_FALSE(lastParticleDump(exp).has_value());	 // only the initial uniform dump
}

TEST_CASE("the exported semantic rawlog carries beams only where the filter scored the scan", "[localization]")
{
	const std::string dir = scratchDir("stock-export-rule");
	exportStockRun(dir, kFrames);
	mrpt::obs::CRawlog rawlog;
	REQUIRE(rawlog.loadFromRawLogFile(dir + "/semantic.rawlog"));
	std::size_t withBeams = 0, without = 0, withGps = 0;
	for (std::size_t i = 0; i < rawlog.size(); ++i)
	{
		if (rawlog.getType(i) != mrpt::obs::CRawlog::etSensoryFrame) continue;
		const auto sf = rawlog.getAsObservations(i);
		const auto scan = sf->getObservationByClass<spf::CObservationSemanticScan>();
		REQUIRE(scan);
		(scan->beams.empty() ? without : withBeams) += 1;
		if (scan->beams.empty()) CHECK(scan->landmarks.empty());
		withGps += scan->hasGps ? 1 : 0;
	}
	CHECK(withBeams + without == kFrames);
	// The small scenario drives ~0.1 m per frame: a scan is due about every second frame.
	CHECK(withBeams > 0);
	CHECK(without > 0);
	CHECK(withGps == kFrames);	// the GPS fix goes out with every frame
}
