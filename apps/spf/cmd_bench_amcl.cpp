// `spf bench amcl`: our filter and the AMCL baseline side by side on one recording: the
// whole-traverse wall and CPU time of each (reading the inputs included, one core), the
// particles each runs with, particle updates per second, and the ratio of the times. The
// target: our filter takes no longer than AMCL at the particle counts each is run with.

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "MapInput.h"
#include "libspf/baseline/AmclBaseline.h"
#include "libspf/baseline/OccupancyGridBuilder.h"
#include "libspf/core/Error.h"
#include "libspf/run/LocalizationRun.h"

namespace
{
struct BenchAmclOptions
{
	std::string map, rawlog, config, grid, json, defaults = "nav2";
	std::uint64_t seed = 1;
	std::size_t maxFrames = 0;
	std::vector<double> pose;
	bool gnss = false, noTarget = false;
};

struct Timed
{
	double wall = 0, cpu = 0;
	double frontEndS = 0, likelihoodS = 0, predictionS = 0;	 // our filter's own split (wall)
	double particleUpdates = 0, meanParticles = 0;
	std::size_t updates = 0;
};

template <class F>
Timed timed(F&& f)
{
	Timed t;
	const double cpu0 = spf::cli::processCpuSeconds();
	const auto w0 = std::chrono::steady_clock::now();
	f(t);
	t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
	t.cpu = spf::cli::processCpuSeconds() - cpu0;
	return t;
}

void runBenchAmcl(const BenchAmclOptions& b)
{
	if (b.defaults != "nav2" && b.defaults != "ros1") throw spf::Error("bench amcl: --defaults is nav2 or ros1");
	spf::LocalizationRunSetup setup;
	setup.mapPath = b.map;
	setup.rawlogPath = b.rawlog;
	setup.configPath = b.config;
	setup.seed = b.seed;
	setup.maxFrames = b.maxFrames;
	const Timed ours = timed([&](Timed& t) {
		const auto r = spf::runLocalization(setup);
		t.updates = r.steps;
		t.meanParticles = r.meanParticles;
		t.particleUpdates = r.meanParticles * static_cast<double>(r.steps);
		t.frontEndS = r.frontEndTime.totalMs / 1000.0;
		t.likelihoodS = r.likelihoodTime.totalMs / 1000.0;
		t.predictionS = r.predictionResamplingTime.totalMs / 1000.0;
	});

	spf::AmclOptions o = b.defaults == "ros1" ? spf::AmclOptions::ros1() : spf::AmclOptions{};
	o.seed = b.seed;
	o.gnss = b.gnss;
	if (!b.pose.empty()) spf::setInitPose(o, b.pose);
	o.origin = spf::cli::originFrom("", b.map, "");
	const Timed amcl = timed([&](Timed& t) {
		spf::GridInfo info;
		const auto grid = spf::loadGridDirectory(b.grid, &info);
		auto frames = spf::readRawlogFrames(b.rawlog);
		if (b.maxFrames > 0 && frames.size() > b.maxFrames) frames.resize(b.maxFrames);
		const auto r = spf::runAmcl(*grid, frames, o);
		t.updates = r.updates;
		t.meanParticles = r.meanParticles;
		t.particleUpdates = static_cast<double>(r.particleUpdates);
	});

	auto line = [](const char* name, const Timed& t) {
		std::printf(
			"%-22s %9.2f %9.2f %8zu %10.0f %14.0f %14.0f\n", name, t.wall, t.cpu, t.updates, t.meanParticles,
			t.particleUpdates, t.cpu > 0 ? t.particleUpdates / t.cpu : 0.0);
	};
	std::printf("whole traverse %s, one core (inputs read included)\n", b.rawlog.c_str());
	std::printf(
		"%-22s %9s %9s %8s %10s %14s %14s\n", "method", "wall [s]", "CPU [s]", "updates", "particles", "particle upd.",
		"upd./CPU s");
	line("our filter", ours);
	const std::string amclName = std::string(o.gnss ? "AMCL+GNSS " : "AMCL ") + "(" + b.defaults + ")";
	line(amclName.c_str(), amcl);
	std::printf(
		"our filter's split (wall): front-end %.2f s, likelihood %.2f s, prediction + resampling %.2f s\n",
		ours.frontEndS, ours.likelihoodS, ours.predictionS);
	const double ratio = ours.cpu / amcl.cpu;
	std::printf("CPU time ratio our filter / AMCL: %.2f; wall ratio %.2f\n", ratio, ours.wall / amcl.wall);
	const bool met = ours.cpu <= amcl.cpu;
	std::printf("target: our filter's CPU time <= AMCL's: %s\n", met ? "met" : "NOT met");
	if (!b.json.empty())
	{
		auto j = [](const Timed& t) {
			return nlohmann::json{{"wall_s", t.wall},	{"cpu_s", t.cpu},
								  {"updates", t.updates}, {"mean_particles", t.meanParticles},
								  {"particle_updates", t.particleUpdates},
								  {"particle_updates_per_cpu_s", t.cpu > 0 ? t.particleUpdates / t.cpu : 0.0}};
		};
		std::ofstream out(b.json);
		out << nlohmann::json{{"rawlog", b.rawlog}, {"config", b.config}, {"grid", b.grid}, {"seed", b.seed},
							  {"amcl_defaults", b.defaults}, {"amcl_start", b.pose.empty() ? "gps" : "pose"},
							  {"amcl_gnss", b.gnss}, {"ours", j(ours)}, {"amcl", j(amcl)},
							  {"ours_split_wall_s",
							   {{"front_end", ours.frontEndS}, {"likelihood", ours.likelihoodS},
								{"prediction_resampling", ours.predictionS}}},
							  {"cpu_ratio", ratio}, {"target_met", met}}
				   .dump(2)
			<< "\n";
		if (!out) throw spf::Error(b.json + ": cannot write");
	}
	if (!met && !b.noTarget) throw spf::Error("bench amcl: our filter took longer than AMCL (CPU ratio " + std::to_string(ratio) + ")");
}

void setupBenchAmcl(CLI::App& app)
{
	auto o = std::make_shared<BenchAmclOptions>();
	auto* cmd = spf::cli::benchGroup(app)->add_subcommand(
		"amcl", "Our filter and the AMCL baseline on one recording: wall/CPU time, particle updates/s, ratio");
	cmd->add_option("--map", o->map, "semantic wall map (our filter; the map frame for AMCL's GPS)")->required();
	cmd->add_option("--rawlog", o->rawlog, "recording")->required();
	cmd->add_option("--config", o->config, "our filter's configuration")->required();
	cmd->add_option("--grid", o->grid, "AMCL's grid directory (spf gridmap build)")->required();
	cmd->add_option("--seed", o->seed, "random seed of both")->capture_default_str();
	cmd->add_option("--max-frames", o->maxFrames, "only the first N frames, for both (0: all)")->capture_default_str();
	cmd->add_option("--defaults", o->defaults, "AMCL's parameter defaults: nav2 or ros1")->capture_default_str();
	cmd->add_option("--init-pose", o->pose, "AMCL from a known pose x,y,yaw_deg[,sx,sy,syaw_deg] (default: from the GPS)")
		->delimiter(',')
		->expected(3, 6);
	cmd->add_flag("--gnss", o->gnss, "time AMCL + GNSS instead of AMCL");
	cmd->add_option("--json", o->json, "also write the numbers as JSON");
	cmd->add_flag("--no-target", o->noTarget, "report the target, do not fail when it is missed");
	cmd->callback([o] { runBenchAmcl(*o); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBenchAmcl)
