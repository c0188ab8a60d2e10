// `spf bench simulate --scenario S`: wall and CPU time of a whole `spf simulate` (rawlog with
// camera frames, ground truth, survey, world), the best of a few runs, against a time target
// (the paper-like traverse must generate in under 30 s).

#include <cstdio>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "SimulateSetup.h"
#include "libspf/sim/Simulator.h"

namespace
{
struct BenchSimulateOptions
{
	std::string scenario, layout, survey, surveyConfig;
	unsigned long long seed = 1;
	spf::cli::TimingTarget timing{1, 30.0};
};

void runBenchSimulate(const BenchSimulateOptions& b)
{
	spf::cli::keepImageBuffersInHeap();
	const spf::sim::Scenario sc = spf::sim::loadScenario(b.scenario);
	std::string from;
	const spf::sim::Site site = spf::cli::simulationSite(sc, b.survey, b.surveyConfig, b.layout, from);
	const spf::cli::ScratchFolder scratch("spf_bench_simulate_");
	spf::sim::SimulationSummary s;
	spf::cli::TimingTarget t = b.timing;
	t.timeBestOf([&] { s = spf::sim::runSimulation(site, sc, b.seed, (scratch.path / "out").string(), {}); },
				 [&](int r, double wall, double cpu) {
					 std::printf("  run %d: %d frames (%d camera), %.3f s wall, %.3f s CPU\n", r, s.frames, s.cameraFrames, wall, cpu);
				 });
	std::printf(
		"simulate '%s' on %s: %d frames (%d camera frames), best of %d: %.3f s wall (%.0f frames/s), %.3f s CPU\n",
		sc.name.c_str(), from.c_str(), s.frames, s.cameraFrames, t.repeats, t.bestWall, s.frames / t.bestWall, t.bestCpu);
	t.requireMet("bench simulate", "whole generation");
}

void setupBenchSimulate(CLI::App& app)
{
	auto o = std::make_shared<BenchSimulateOptions>();
	auto* cmd = spf::cli::benchGroup(app)->add_subcommand(
		"simulate", "Time of a whole simulated recording (spf simulate) against a target");
	cmd->add_option("--scenario", o->scenario, "scenario YAML (cfg/sim/*.yaml)")->required();
	auto* survey = cmd->add_option("--survey", o->survey, "world from a survey the map builder reads");
	cmd->add_option("--survey-config", o->surveyConfig, "survey reading config (default: the built-in Riseholme schema)");
	cmd->add_option("--layout", o->layout, "world from a parametric layout YAML")->excludes(survey);
	cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
	o->timing.addOptions(cmd);
	cmd->callback([o] { runBenchSimulate(*o); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBenchSimulate)
