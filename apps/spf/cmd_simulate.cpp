// `spf simulate`: synthetic vineyard recordings with exact ground truth (docs/simulator.md).

#include <cstdio>
#include <string>

#include "CommandRegistry.h"
#include "SimulateSetup.h"
#include "libspf/sim/Simulator.h"

namespace
{
struct SimulateOptions
{
	std::string survey, surveyConfig, layout, scenario, outDir;
	unsigned long long seed = 1;
	bool quiet = false, dataset = false;
};

void runSimulate(const SimulateOptions& o)
{
	spf::cli::keepImageBuffersInHeap();
	using namespace spf::sim;
	Scenario sc = loadScenario(o.scenario);
	if (o.dataset) sc.output.dataset = true;
	std::string worldFrom;
	const Site site = spf::cli::simulationSite(sc, o.survey, o.surveyConfig, o.layout, worldFrom);
	std::fprintf(stderr, "simulate: scenario '%s' on %s, seed %llu\n", sc.name.c_str(), worldFrom.c_str(), o.seed);
	int lastPercent = -10;
	const auto progress = [&](double f) {
		const int pc = static_cast<int>(f * 100);
		if (o.quiet || pc / 10 == lastPercent / 10) return;
		lastPercent = pc;
		std::fprintf(stderr, "simulate: %3d%%\n", pc);
	};
	const SimulationSummary s = runSimulation(site, sc, o.seed, o.outDir, progress);
	for (const auto& w : s.warnings) std::fprintf(stderr, "simulate: warning: %s\n", w.c_str());
	std::printf(
		"simulated %d frames (%.1f s at %.2f Hz), %.1f m driven through %d corridors\n"
		"  lidar scans %d, odometry %d, GPS fixes %d (%d frames in outages), camera frames %d\n"
		"  landmarks %d (%d planted, %d surveyed), clutter objects %d\n"
		"  detections %ld of %ld visible instances (%ld false positives, %ld class confusions)\n"
		"  wrote %s/{run.rawlog, ground_truth.tum, noisy_gps.tum, survey.geojson, world.csv, summary.json%s}\n"
		"  ground truth frame: origin %.10f, %.10f (%s)\n"
		"  generation time %.2f s\n",
		s.frames, s.duration, sc.frameRate, s.travelled, s.corridors, s.lidarScans, s.odometry, s.gpsFixes,
		s.gpsOutageFrames, s.cameraFrames, s.landmarks, s.landmarksPresent, s.surveyed, s.clutter, s.detections,
		s.visibleInstances, s.falsePositives, s.confusedDetections, o.outDir.c_str(), sc.output.dataset ? ", dataset/" : "",
		s.groundTruthOrigin.latDeg(), s.groundTruthOrigin.lonDeg(),
		s.groundTruthInMapFrame ? "that of `spf map build survey.geojson`" : "the simulator's", s.seconds);
}

void setupSimulate(CLI::App& app)
{
	auto opts = std::make_shared<SimulateOptions>();
	auto* cmd = app.add_subcommand("simulate", "Simulate a vineyard traverse: rawlog, ground truth, survey, dataset");
	auto* survey = cmd->add_option("--survey", opts->survey, "world from a survey the map builder reads");
	cmd->add_option("--survey-config", opts->surveyConfig, "survey reading config (default: the built-in Riseholme schema)");
	auto* layout = cmd->add_option("--layout", opts->layout, "world from a parametric layout YAML");
	survey->excludes(layout);
	cmd->add_option("--scenario", opts->scenario, "scenario YAML (cfg/sim/*.yaml)")->required();
	cmd->add_option("-o,--out", opts->outDir, "output folder")->required();
	cmd->add_option("--seed", opts->seed, "random seed (same seed, same files)");
	cmd->add_flag("--dataset", opts->dataset, "also write OUTDIR/dataset/ (flat folder layout)");
	cmd->add_flag("-q,--quiet", opts->quiet, "no progress on stderr");
	cmd->callback([opts] { runSimulate(*opts); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupSimulate)
