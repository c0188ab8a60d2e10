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
#include "libspf/run/LocalizationRun.h"

namespace
{
// The options bind straight into the run's setup: nothing to copy.
void setupLocalize(CLI::App& app)
{
	auto setup = std::make_shared<spf::LocalizationRunSetup>();
	auto quiet = std::make_shared<bool>(false);
	auto* cmd = app.add_subcommand("localize", "Localise a rawlog on a semantic wall map");
	cmd->add_option("--map", setup->mapPath, "Semantic wall map (spf map build)")->required();
	cmd->add_option("--rawlog", setup->rawlogPath, "Recording (spf import / spf simulate)")->required();
	cmd->add_option("--config", setup->configPath, "Localiser configuration (YAML, e.g. cfg/riseholme.yaml)")->required();
	cmd->add_option("-o,--out", setup->outDir, "Output directory")->required();
	cmd->add_option("--seed", setup->seed, "Random seed (identical output for identical seed)");
	cmd->add_option("--gt", setup->gtPath, "Ground truth TUM: prints the APE at the end");
	cmd->add_option("--max-frames", setup->maxFrames, "Stop after this many frames (0: all)");
	cmd->add_flag("--smooth", setup->smooth,
		"Recorded data: also write the smoothed trajectory, every step re-estimated with the later observations (trajectory_smoothed.tum)");
	cmd->add_option("--export-semantic-rawlog", setup->semanticRawlogPath,
		"Also write the semantic scans + odometry as a rawlog for the stock pf-localization app");
	cmd->add_option("--export-pf-ini", setup->stockAppIniPath,
		"With --export-semantic-rawlog: an ini for the stock pf-localization app (MRPT's pose-only filter on the same map and likelihood)");
	cmd->add_flag("-q,--quiet", *quiet, "No progress display");
	cmd->add_flag("--strict", setup->strict, "A truncated rawlog is an error (default: a warning, also in summary.json)");
	cmd->callback([setup, quiet] {
		setup->progress = !*quiet;
		std::printf("%s", spf::formatRunSummary(spf::runLocalization(*setup)).c_str());
	});
}
}  // namespace

SPF_REGISTER_COMMANDS(setupLocalize)
