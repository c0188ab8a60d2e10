// `spf sim stats`: the error statistics of a real recording and of simulated ones side by side
// (libspf/sim/RecordingStats.h), to calibrate a scenario against the real traverse.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "SimulateSetup.h"
#include "libspf/core/PathChecks.h"
#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/sim/RecordingStats.h"
#include "libspf/sim/Simulator.h"

namespace
{
namespace fs = std::filesystem;
using namespace spf;
using namespace spf::sim;

struct StatsOptions
{
	std::string realGt, survey, scenario, json, markdown;
	std::vector<std::string> reals, sims;
	std::string seeds = "1";
	int stride = 5;
	double tolerance = 0.2;
	bool check = false;
};

// A recording given on the command line: a dataset folder (data.csv), a simulator output
// folder (run.rawlog + ground_truth.tum, its survey.geojson unless --survey), or a rawlog file
// with its ground truth.
StatsRecording loadRecording(const std::string& path, const std::string& gt, const std::string& survey, int stride)
{
	const fs::path p(path);
	if (spf::isDirectory(p))
	{
		if (spf::pathExists(p / "data.csv"))
		{
			if (survey.empty()) throw Error(path + ": a dataset folder needs --survey");
			return loadDatasetRecording(path, survey, stride);
		}
		if (spf::pathExists(p / "run.rawlog"))
			return loadRawlogRecording((p / "run.rawlog").string(), gt.empty() ? (p / "ground_truth.tum").string() : gt,
				survey.empty() ? (p / "survey.geojson").string() : survey, stride);
		throw Error(path + ": neither a dataset folder (data.csv) nor a simulator output (run.rawlog)");
	}
	if (gt.empty()) throw Error(path + ": a rawlog needs its ground truth (--real-gt)");
	if (survey.empty()) throw Error(path + ": a rawlog needs --survey");
	return loadRawlogRecording(path, gt, survey, stride);
}

std::vector<unsigned long long> parseSeeds(const std::string& s)
{
	std::vector<unsigned long long> out;
	try
	{
		std::size_t start = 0;
		while (start <= s.size())
		{
			const std::size_t comma = std::min(s.find(',', start), s.size());
			const std::string item = s.substr(start, comma - start);
			const std::size_t dash = item.find('-');
			if (dash == std::string::npos)
				out.push_back(std::stoull(item));
			else
				for (unsigned long long k = std::stoull(item.substr(0, dash)), e = std::stoull(item.substr(dash + 1)); k <= e; ++k)
					out.push_back(k);
			start = comma + 1;
		}
	}
	catch (const std::exception&)
	{
		throw Error("--seeds: expected a list like 1-10 or 1,3,5, got '" + s + "'");
	}
	if (out.empty() || out.size() > 1000) throw Error("--seeds: 1 to 1000 seeds");
	return out;
}

struct Row
{
	std::string key, label, unit;
	std::optional<double> real;	 //!< mean over the real recordings
	double realStd = 0;
	std::vector<double> reals, sim;
	double mean = 0, std = 0;
	std::optional<double> relative;	 //!< (mean - real) / |real|
};

std::string fmt(double v)
{
	char b[32];
	const double a = std::abs(v);
	std::snprintf(b, sizeof b, a >= 100 ? "%.0f" : a >= 10 ? "%.1f" : a >= 1 ? "%.2f" : "%.3f", v);
	return b;
}

nlohmann::json statsJson(const std::string& name, const RecordingStats& s)
{
	nlohmann::json j;
	j["recording"] = name;
	for (const auto& v : s.values) j["stats"][v.key] = v.value ? nlohmann::json(*v.value) : nlohmann::json(nullptr);
	for (const auto& t : s.turns)
		j["turns"].push_back({{"begin", t.begin}, {"end", t.end}, {"truth_deg", t.truthDeg}, {"odometry_deg", t.odomDeg},
			{"ratio", t.ratio()}});
	for (const auto& st : s.stretches)
		j["stretches"].push_back(
			{{"begin", st.begin}, {"end", st.end}, {"length_m", st.lengthM}, {"span_m", st.spanM}, {"drift_deg_per_m", st.driftDegPerM}});
	return j;
}

using MeasuredRuns = std::vector<std::pair<std::string, RecordingStats>>;

/** Measures each recording given (real ones with the real ground truth and survey). */
MeasuredRuns measureRecordings(const std::vector<std::string>& paths, const std::string& gt, const std::string& survey,
	int stride, const RecordingStatsOptions& opts)
{
	MeasuredRuns runs;
	for (const auto& path : paths)
	{
		std::fprintf(stderr, "sim stats: measuring %s\n", path.c_str());
		runs.emplace_back(path, computeRecordingStats(loadRecording(path, gt, survey, stride), opts));
	}
	return runs;
}

/** Simulates --scenario once per seed in a scratch folder and measures each run. */
void measureScenario(const StatsOptions& o, const RecordingStatsOptions& opts, MeasuredRuns& sims)
{
	const Scenario sc = loadScenario(o.scenario);
	std::string from;
	const Site site = cli::simulationSite(sc, "", "", "", from);
	const cli::ScratchFolder scratch("spf_sim_stats_");
	for (unsigned long long seed : parseSeeds(o.seeds))
	{
		std::fprintf(stderr, "sim stats: simulating '%s' seed %llu\n", sc.name.c_str(), seed);
		const std::string dir = (scratch.path / ("s" + std::to_string(seed))).string();
		runSimulation(site, sc, seed, dir);
		sims.emplace_back(sc.name + " seed " + std::to_string(seed), computeRecordingStats(loadRecording(dir, "", "", o.stride), opts));
		fs::remove_all(dir);
	}
}

void meanStd(const std::vector<double>& x, double& mean, double& std)
{
	mean = std = 0;
	for (double v : x) mean += v;
	mean /= double(x.size());
	for (double v : x) std += (v - mean) * (v - mean);
	std = std::sqrt(std / double(x.size()));
}

std::vector<double> valuesOf(const MeasuredRuns& runs, const std::string& key)
{
	std::vector<double> x;
	for (const auto& [name, s] : runs)
		if (const StatValue* sv = s.find(key); sv && sv->value) x.push_back(*sv->value);
	return x;
}

/** One row per statistic of the first real recording. Several real recordings are draws of the
 * same traverse (its GPS degraded with different seeds): the real value is their mean, like the
 * simulated one. */
std::vector<Row> compareStats(const MeasuredRuns& reals, const MeasuredRuns& sims)
{
	std::vector<Row> rows;
	for (const auto& v : reals.front().second.values)
	{
		Row r{v.key, v.label, v.unit, std::nullopt, 0, valuesOf(reals, v.key), valuesOf(sims, v.key), 0, 0, {}};
		if (!r.reals.empty())
		{
			double m = 0;
			meanStd(r.reals, m, r.realStd);
			r.real = m;
		}
		if (!r.sim.empty())
		{
			meanStd(r.sim, r.mean, r.std);
			if (r.real && *r.real != 0) r.relative = (r.mean - *r.real) / std::abs(*r.real);
		}
		rows.push_back(r);
	}
	return rows;
}

std::string realText(const Row& r)
{
	return !r.real ? std::string("-") : r.realStd > 1e-9 * std::abs(*r.real) ? fmt(*r.real) + " ± " + fmt(r.realStd) : fmt(*r.real);
}

// Counts (turns, frames) describe the recordings; they are not statistics to match.
bool compared(const Row& r) { return r.key != "turns" && r.key != "lidar_frames"; }

/** Prints the side-by-side table; returns how many compared statistics are outside the tolerance. */
int printComparison(const std::vector<Row>& rows, double tolerance, std::size_t reals, std::size_t sims)
{
	int outside = 0;
	std::printf("%-62s %20s %20s %9s\n", "statistic", "real", "simulated (mean ± std)", "sim/real");
	for (const auto& r : rows)
	{
		const std::string label = r.label + (r.unit.empty() ? "" : " [" + r.unit + "]");
		const bool bad = compared(r) && r.relative && std::abs(*r.relative) > tolerance;
		outside += bad;
		std::printf("%-62s %20s %20s %9s%s\n", label.c_str(), realText(r).c_str(),
			r.sim.empty() ? "-" : (fmt(r.mean) + " ± " + fmt(r.std)).c_str(),
			r.relative ? fmt(1 + *r.relative).c_str() : "-", bad ? "  outside" : "");
	}
	std::printf("%zu real and %zu simulated recording(s); %d statistic(s) outside ±%.0f %% of the real value\n", reals, sims, outside,
		100 * tolerance);
	return outside;
}

void writeStatsJson(const std::string& path, double tolerance, const MeasuredRuns& reals, const MeasuredRuns& sims,
	const std::vector<Row>& rows, int outside)
{
	nlohmann::json j;
	j["tolerance"] = tolerance;
	for (const auto& [name, s] : reals) j["real"].push_back(statsJson(name, s));
	for (const auto& [name, s] : sims) j["simulated"].push_back(statsJson(name, s));
	for (const auto& r : rows)
	{
		nlohmann::json jr{{"key", r.key}, {"label", r.label}, {"unit", r.unit}, {"compared", compared(r)}};
		jr["real"] = r.real ? nlohmann::json(*r.real) : nlohmann::json(nullptr);
		if (!r.reals.empty()) jr["real_values"] = r.reals;
		if (!r.sim.empty()) jr["sim_mean"] = r.mean, jr["sim_std"] = r.std, jr["sim_values"] = r.sim;
		jr["relative"] = r.relative ? nlohmann::json(*r.relative) : nlohmann::json(nullptr);
		j["rows"].push_back(jr);
	}
	j["outside"] = outside;
	spf::writeFileAtomically(path, j.dump(2) + "\n");
}

void writeStatsMarkdown(const std::string& path, std::size_t reals, std::size_t sims, const std::vector<Row>& rows)
{
	spf::AtomicFile file(path);
	std::ostream& f = file.stream();
	f << "| statistic | real" << (reals > 1 ? " (mean ± std, " + std::to_string(reals) + " recordings)" : "")
	  << " | simulated (mean ± std, " << sims << " runs) | sim / real |\n|---|---:|---:|---:|\n";
	for (const auto& r : rows)
		f << "| " << r.label << (r.unit.empty() ? "" : " [" + r.unit + "]") << " | " << (r.real ? realText(r) : "–")
		  << " | " << (r.sim.empty() ? "–" : fmt(r.mean) + " ± " + fmt(r.std)) << " | "
		  << (r.relative && compared(r) ? fmt(1 + *r.relative) : "") << " |\n";
	file.commit();
}

void runStats(const StatsOptions& o)
{
	if (o.sims.empty() && o.scenario.empty()) throw Error("sim stats: give --sim OUTDIR... or --scenario S.yaml");
	const RecordingStatsOptions opts;
	const MeasuredRuns reals = measureRecordings(o.reals, o.realGt, o.survey, o.stride, opts);
	MeasuredRuns sims = measureRecordings(o.sims, "", "", o.stride, opts);
	if (!o.scenario.empty()) measureScenario(o, opts, sims);
	const std::vector<Row> rows = compareStats(reals, sims);
	const int outside = printComparison(rows, o.tolerance, reals.size(), sims.size());
	if (!o.json.empty()) writeStatsJson(o.json, o.tolerance, reals, sims, rows, outside);
	if (!o.markdown.empty()) writeStatsMarkdown(o.markdown, reals.size(), sims.size(), rows);
	if (o.check && outside > 0)
		throw Error("sim stats: " + std::to_string(outside) + " statistic(s) outside the tolerance");
}

void setupSimCommands(CLI::App& app)
{
	auto* group = app.add_subcommand("sim", "Simulator tools");
	group->require_subcommand(1);
	auto o = std::make_shared<StatsOptions>();
	auto* cmd = group->add_subcommand("stats",
		"Error statistics (odometry turns and drift, LiDAR returns and detector scores, GPS error) of a real "
		"recording and of simulated ones, side by side");
	cmd->add_option("--real", o->reals,
		   "the real recording: a rawlog (with --real-gt and --survey), a dataset folder (data.csv, with --survey) "
		   "or a simulator output folder; several: draws of the same traverse (e.g. its GPS degraded with "
		   "different seeds), the real value is their mean")
		->required();
	cmd->add_option("--real-gt", o->realGt, "ground truth TUM of the real rawlog");
	cmd->add_option("--survey", o->survey, "survey of the real recording's landmarks (GeoJSON, ...)");
	auto* sims = cmd->add_option("--sim", o->sims, "simulator output folders (spf simulate -o DIR)");
	cmd->add_option("--scenario", o->scenario, "simulate this scenario (seeds --seeds) and measure each run")->excludes(sims);
	cmd->add_option("--seeds", o->seeds, "seeds for --scenario: 1-10, 1,3,5 (default 1)");
	cmd->add_option("--stride", o->stride, "LiDAR figures on every N-th frame")->check(CLI::PositiveNumber)->capture_default_str();
	cmd->add_option("--tolerance", o->tolerance, "relative tolerance of the comparison")->capture_default_str();
	cmd->add_option("--json", o->json, "write everything (per run, per turn) as JSON");
	cmd->add_option("--markdown", o->markdown, "write the side-by-side table as Markdown");
	cmd->add_flag("--check", o->check, "fail (exit 1) when a statistic is outside the tolerance");
	cmd->callback([o] { runStats(*o); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupSimCommands)
