// spf localize: the main job. Rawlog + semantic wall map + config -> trajectory, per-step
// diagnostics and a summary.

#include <mrpt/config/CConfigFileMemory.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "CommandRegistry.h"
#include "libspf/core/Error.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/localization/LocalizationRun.h"

namespace
{
struct LocalizeArgs
{
	std::string map, rawlog, config, outDir, gt, semanticRawlog, stockIni;
	std::uint64_t seed = 1;
	std::size_t maxFrames = 0;
	bool quiet = false;
};

void runLocalize(const LocalizeArgs& a)
{
	spf::LocalizationRunSetup setup;
	setup.mapPath = a.map;
	setup.rawlogPath = a.rawlog;
	setup.configPath = a.config;
	setup.outDir = a.outDir;
	setup.gtPath = a.gt;
	setup.seed = a.seed;
	setup.maxFrames = a.maxFrames;
	setup.progress = !a.quiet;
	setup.semanticRawlogPath = a.semanticRawlog;
	setup.stockAppIniPath = a.stockIni;
	const spf::LocalizationRunResult r = spf::runLocalization(setup);
	std::printf("%s", spf::formatRunSummary(r).c_str());
}

void setupLocalize(CLI::App& app)
{
	auto args = std::make_shared<LocalizeArgs>();
	auto* cmd = app.add_subcommand("localize", "Localise a rawlog on a semantic wall map");
	cmd->add_option("--map", args->map, "Semantic wall map (spf map build)")->required();
	cmd->add_option("--rawlog", args->rawlog, "Recording (spf import / spf simulate)")->required();
	cmd->add_option("--config", args->config, "Localiser configuration (YAML, e.g. cfg/riseholme.yaml)")->required();
	cmd->add_option("-o,--out", args->outDir, "Output directory")->required();
	cmd->add_option("--seed", args->seed, "Random seed (identical output for identical seed)");
	cmd->add_option("--gt", args->gt, "Ground truth TUM: prints the APE at the end");
	cmd->add_option("--max-frames", args->maxFrames, "Stop after this many frames (0: all)");
	cmd->add_option("--export-semantic-rawlog", args->semanticRawlog,
		"Also write the semantic scans + odometry as a rawlog for the stock pf-localization app");
	cmd->add_option("--export-pf-ini", args->stockIni,
		"With --export-semantic-rawlog: the ini that runs the same filter in the stock pf-localization app");
	cmd->add_flag("-q,--quiet", args->quiet, "No progress display");
	cmd->callback([args] { runLocalize(*args); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupLocalize)
