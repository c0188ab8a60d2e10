// End to end: `spf localize` (as the library call runLocalization, the CLI's only code path)
// on the small simulated scenario: convergence against the ground truth, determinism for a
// seed, and the contents of the three output files.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "../support/RunCli.h"
#include "SimulatedScenario.h"
#include "libspf/eval/TrajectoryEvaluation.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/run/LocalizationRun.h"

using namespace spf::test;

namespace
{
spf::LocalizationRunResult localizeSmall(int scenarioSeed, const std::string& config, std::uint64_t seed,
	const std::string& outDir = "")
{
	const auto& s = smallScenario(scenarioSeed);
	spf::LocalizationRunSetup setup;
	setup.mapPath = s.map;
	setup.rawlogPath = s.rawlog;
	setup.configPath = sourcePath(config);
	setup.gtPath = s.groundTruth;
	setup.outDir = outDir;
	setup.seed = seed;
	return spf::runLocalization(setup);
}

std::vector<std::string> lines(const std::string& text)
{
	std::vector<std::string> out;
	std::istringstream in(text);
	for (std::string l; std::getline(in, l);) out.push_back(l);
	return out;
}

std::vector<std::string> split(const std::string& line, char sep = ',')
{
	std::vector<std::string> out;
	std::string cell;
	std::istringstream in(line);
	while (std::getline(in, cell, sep)) out.push_back(cell);
	if (!line.empty() && line.back() == sep) out.emplace_back();
	return out;
}

// steps.csv without its wall-clock timing columns (which differ from run to run by nature).
std::string stepsWithoutTiming(const std::string& csv)
{
	const auto rows = lines(csv);
	REQUIRE(!rows.empty());
	const auto header = split(rows[0]);
	std::set<std::size_t> timing;
	for (std::size_t i = 0; i < header.size(); ++i)
		if (header[i].size() > 3 && header[i].compare(header[i].size() - 3, 3, "_ms") == 0) timing.insert(i);
	REQUIRE(timing.size() == 3);
	std::string out;
	for (const auto& r : rows)
	{
		const auto cells = split(r);
		for (std::size_t i = 0; i < cells.size(); ++i)
			if (!timing.count(i)) out += cells[i] + ",";
		out += "\n";
	}
	return out;
}
}  // namespace

// Convergence bounds, from measurements (docs/localization.md, "Tests and measured accuracy").
// cfg/camera.yaml, localiser seed 1, small scenario seeds 1..6: APE RMSE 0.27, 0.77, 0.72, 0.61,
// 1.43, 1.16 m; GPS alone on the same runs: 1.73, 1.72, 1.81, 1.98, 2.20, 1.51 m. Scenario
// seed 1 with localiser seeds 1..5: 0.27, 0.69, 0.39, 0.48, 0.47 m. The filter sometimes holds
// a neighbouring corridor (2.5 m rows) for part of this short (25 s) run with the scenario's
// biased (gm) GPS, so a single run is only bounded below one row spacing; on average it must
// clearly beat GPS alone.
constexpr double kRowSpacing = 2.5;	 // cfg/sim/layout-small.yaml
constexpr double kCameraApeBound = 0.8 * kRowSpacing;  // per run: worst of seeds 1..3 is 0.77 m
constexpr double kCameraVsGpsRatio = 0.7;  // mean APE / mean GPS-only APE; measured 0.33 (seeds 1..3)

double gpsOnlyApe(const SimulatedScenario& s)
{
	return spf::eval::evaluateTrajectories(spf::readTum(s.groundTruth), spf::readTum(s.dir + "/noisy_gps.tum"),
		spf::eval::EvaluationOptions{})
		.apeTranslation.rmse;
}

TEST_CASE("localize converges on the small simulated scenario with camera semantics", "[localization]")
{
	double sumApe = 0, sumGps = 0;
	for (const int scenarioSeed : {1, 2, 3})
	{
		const auto r = localizeSmall(scenarioSeed, "cfg/camera.yaml", 1);
		REQUIRE(r.apeRmse.has_value());
		const double gps = gpsOnlyApe(smallScenario(scenarioSeed));
		INFO("scenario seed " << scenarioSeed << ", GPS alone " << gps << " m\n" << spf::formatRunSummary(r));
		CHECK(r.steps > 50);
		CHECK(r.semanticBeams > 0);
		CHECK(*r.apeRmse < kCameraApeBound);
		sumApe += *r.apeRmse;
		sumGps += gps;
	}
	INFO("mean APE " << sumApe / 3 << " m, mean GPS-only APE " << sumGps / 3 << " m");
	CHECK(sumApe < kCameraVsGpsRatio * sumGps);
}

// The accuracy target for camera semantics, on the small scenario (APE <= 0.3 m on every run). Not
// met yet (see the measurements above): hidden, run it with `test_localization "[target]"`.
TEST_CASE("localize reaches the 0.3 m APE target on the small scenario", "[.][target]")
{
	for (const int scenarioSeed : {1, 2, 3, 4, 5, 6})
	{
		const auto r = localizeSmall(scenarioSeed, "cfg/camera.yaml", 1);
		INFO("scenario seed " << scenarioSeed);
		CHECK(*r.apeRmse <= 0.3);
	}
}

// cfg/riseholme.yaml (LiDAR-only semantics, tuned for the real traverse) on the same
// scenario, seeds 1..6: APE 1.43, 0.43, 1.23, 1.44, 1.43, 1.37 m (GPS alone 1.51-2.20 m; before
// the point-landmark term 3.1-4.8 m). Asserted: the detector finds the simulated trunks and
// posts, more semantic beams hit a wall of their own class than of another, and the run stays
// below the same per-run bound as the camera runs.
TEST_CASE("localize with the LiDAR-only front-end (cfg/riseholme.yaml) on the small scenario", "[localization]")
{
	const std::string out = scratchDir("lidar");
	const auto r = localizeSmall(1, "cfg/riseholme.yaml", 1, out);
	INFO(spf::formatRunSummary(r));
	CHECK(r.frontEnd == "lidar");
	CHECK(r.semanticBeams > 100);
	const auto rows = lines(readFile(out + "/steps.csv"));
	REQUIRE(rows.size() == r.steps + 1);
	// Columns by name: steps.csv grows columns as the filter state does.
	const auto header = split(rows[0]);
	const auto column = [&](const std::string& name) {
		const auto it = std::find(header.begin(), header.end(), name);
		REQUIRE(it != header.end());
		return std::size_t(it - header.begin());
	};
	const std::size_t correctCol = column("correct_hits"), wrongCol = column("wrong_hits");
	long correct = 0, wrong = 0;
	for (std::size_t i = 1; i < rows.size(); ++i)
	{
		const auto c = split(rows[i]);
		correct += std::stol(c[correctCol]);
		wrong += std::stol(c[wrongCol]);
	}
	INFO("correct hits " << correct << ", wrong hits " << wrong);
	CHECK(correct > wrong);
	for (const auto& p : r.trajectory) CHECK((std::isfinite(p.x) && std::isfinite(p.y)));
	REQUIRE(r.apeRmse.has_value());
	CHECK(*r.apeRmse < kCameraApeBound);
}

TEST_CASE("localize is deterministic for a seed", "[localization]")
{
	const std::string a = scratchDir("det-a"), b = scratchDir("det-b"), c = scratchDir("det-c");
	localizeSmall(1, "cfg/camera.yaml", 7, a);
	localizeSmall(1, "cfg/camera.yaml", 7, b);
	localizeSmall(1, "cfg/camera.yaml", 8, c);
	const std::string ta = readFile(a + "/trajectory.tum"), tb = readFile(b + "/trajectory.tum"),
					  tc = readFile(c + "/trajectory.tum");
	REQUIRE(!ta.empty());
	CHECK(ta == tb);  // byte-identical
	CHECK(ta != tc);
	// steps.csv: byte-identical except its three per-step wall-clock timing columns.
	const std::string sa = readFile(a + "/steps.csv"), sb = readFile(b + "/steps.csv"), sc = readFile(c + "/steps.csv");
	CHECK(stepsWithoutTiming(sa) == stepsWithoutTiming(sb));
	CHECK(stepsWithoutTiming(sa) != stepsWithoutTiming(sc));
}

TEST_CASE("localize CLI: same seed, same trajectory; summary printed with the APE", "[localization]")
{
	const auto& s = smallScenario(1);
	const std::string a = scratchDir("cli-a"), b = scratchDir("cli-b");
	const std::string common = "localize -q --map " + s.map + " --rawlog " + s.rawlog + " --config " +
		sourcePath("cfg/camera.yaml") + " --gt " + s.groundTruth + " --seed 5 -o ";
	const auto ra = runCli(common + a), rb = runCli(common + b);
	INFO(ra.output);
	REQUIRE(ra.exitCode == 0);
	REQUIRE(rb.exitCode == 0);
	CHECK(readFile(a + "/trajectory.tum") == readFile(b + "/trajectory.tum"));
	CHECK(ra.output.find("APE (translation RMSE, no alignment):") != std::string::npos);
	CHECK(ra.output.find("frames ") != std::string::npos);
}

TEST_CASE("localize outputs: trajectory.tum, steps.csv and summary.json", "[localization]")
{
	const auto& s = smallScenario(1);
	const std::string out = scratchDir("outputs");
	const auto r = localizeSmall(1, "cfg/camera.yaml", 3, out);

	// The rawlog's frames: the filter steps from the first frame with a GPS fix onwards, one
	// pose per frame, stamped with the frame's observation timestamp.
	std::vector<double> frameStamps;
	std::size_t firstFix = SIZE_MAX;
	{
		spf::RawlogFrameReader reader(s.rawlog);
		spf::RawlogFrame f;
		while (reader.next(f))
		{
			if (f.gps && firstFix == SIZE_MAX) firstFix = frameStamps.size();
			frameStamps.push_back(f.stamp());
		}
	}
	REQUIRE(firstFix != SIZE_MAX);
	CHECK(r.frames == frameStamps.size());
	CHECK(r.steps == frameStamps.size() - firstFix);

	const auto traj = spf::readTum(out + "/trajectory.tum");
	REQUIRE(traj.size() == r.steps);
	for (std::size_t i = 0; i < traj.size(); ++i)
	{
		INFO("pose " << i);
		// Same numbers as the rawlog's timestamps (TUM keeps microseconds).
		REQUIRE(traj[i].t == Approx(frameStamps[firstFix + i]).margin(1e-5));
		CHECK(traj[i].z == 0);
		CHECK(std::hypot(traj[i].qz, traj[i].qw) == Approx(1.0));
	}

	// steps.csv: the documented columns, one row per step, numbers where numbers are due.
	const auto rows = lines(readFile(out + "/steps.csv"));
	REQUIRE(rows.size() == r.steps + 1);
	const std::vector<std::string> expected = {"t", "x", "y", "yaw", "std_x", "std_y", "std_yaw_deg", "particles",
		"ess", "resampled", "rotation_scale", "rotation_scale_std", "translation_scale", "translation_scale_std", "gps_bias_x", "gps_bias_y", "gps_used",
		"gps_outlier", "beams_pole", "beams_trunk", "beams_background", "correct_hits", "wrong_hits", "misses",
		"background_hits", "background_misses", "beams_free", "free_space_hits", "landmarks", "gps_residual", "frontend_ms", "likelihood_ms",
		"prediction_resampling_ms"};
	CHECK(split(rows[0]) == expected);
	const auto col = [&](const std::string& name) {
		return std::size_t(std::find(expected.begin(), expected.end(), name) - expected.begin());
	};
	std::size_t withGps = 0, semanticRows = 0;
	for (std::size_t i = 1; i < rows.size(); ++i)
	{
		const auto c = split(rows[i]);
		INFO(rows[i]);
		REQUIRE(c.size() == expected.size());
		CHECK(std::stod(c[0]) == Approx(traj[i - 1].t).margin(1e-5));
		CHECK(std::stod(c[1]) == Approx(traj[i - 1].x).margin(1e-3));
		const auto particles = std::stoul(c[7]);
		// filter.init_particles until the first resampling, then filter.particles
		CHECK((particles == 500 || particles == 2000));
		const double ess = std::stod(c[8]);
		CHECK(ess >= 0);
		CHECK(ess <= 1.0 + 1e-9);
		const double scale = std::stod(c[10]);
		CHECK(scale >= 0.5);  // motion.rotation_scale_min / _max
		CHECK(scale <= 1.5);
		if (!c[col("gps_residual")].empty()) ++withGps;
		if (std::stoul(c[col("beams_pole")]) + std::stoul(c[col("beams_trunk")]) > 0) ++semanticRows;
	}
	CHECK(withGps > 0);
	CHECK(semanticRows > 0);

	// summary.json: the documented keys, consistent with the run.
	nlohmann::json j = nlohmann::json::parse(readFile(out + "/summary.json"));
	for (const char* key : {"map", "rawlog", "config", "seed", "frontend", "frames", "steps", "semantic_beams",
			 "background_beams", "free_beams", "mean_particles", "max_particles", "resamplings", "gps_outliers",
			 "moves_across_rows", "turns_round", "final_rotation_scale", "final_translation_scale",
			 "timing", "ape_rmse_m"})
		CHECK(j.contains(key));
	for (const char* key : {"frontend", "filter", "likelihood", "prediction_resampling"})
		for (const char* stat : {"mean_ms", "p95_ms", "max_ms", "total_ms"}) CHECK(j["timing"][key].contains(stat));
	CHECK(j["timing"].contains("wall_s"));
	CHECK(j["seed"] == 3);
	CHECK(j["frontend"] == "camera");
	CHECK(j["steps"] == r.steps);
	CHECK(j["frames"] == r.frames);
	CHECK(j["ape_rmse_m"].get<double>() == Approx(*r.apeRmse));
	CHECK(j["moves_across_rows"] == r.movesAcrossRows);
	CHECK(j["turns_round"] == r.turnsRound);
}
