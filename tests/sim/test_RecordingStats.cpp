#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include "SimTestRun.h"
#include "libspf/geo/TrackHeading.h"
#include "libspf/sim/RecordingStats.h"

using namespace spf::sim;

TEST_CASE("sim stats: U-turns are found in a heading track and centred on the turn", "[sim]")
{
	// 3 turns of +-180 degrees over 20 frames each, 100 frames apart, small wiggle between.
	std::vector<double> h;
	double a = 0;
	for (int k = 0; k < 400; ++k)
	{
		const int phase = k % 130;
		if (k >= 50 && phase >= 50 && phase < 70 && k < 390) a += ((k / 130) % 2 ? -1 : 1) * M_PI / 20;
		h.push_back(a + 0.01 * std::sin(k));
	}
	const auto turns = findTurns(h, 80, 150 * M_PI / 180);
	REQUIRE(turns.size() == 3);
	for (std::size_t i = 0; i < turns.size(); ++i)
	{
		const double centre = 0.5 * double(turns[i].first + turns[i].second);
		CHECK(centre == Approx(60 + 130.0 * i).margin(3));
		CHECK(std::abs(h[turns[i].second] - h[turns[i].first]) == Approx(M_PI).margin(0.05));
	}
	CHECK(findTurns(h, 80, 200 * M_PI / 180).empty());
}

TEST_CASE("sim stats: the correlation time of white noise plus a Gauss-Markov bias is the bias's", "[sim]")
{
	const double dt = 1 / 3.4, tau = 30;
	std::mt19937_64 rng(5);
	std::normal_distribution<double> n01(0, 1);
	const double phi = std::exp(-dt / tau);
	double b = 0;
	std::vector<double> e;
	for (int i = 0; i < 200000; ++i)
	{
		b = phi * b + std::sqrt(1 - phi * phi) * n01(rng);
		e.push_back(b + n01(rng));	// bias 1 m + white 1 m
	}
	const auto t = correlationTime({e}, dt);
	REQUIRE(t);
	CHECK(*t == Approx(tau).epsilon(0.1));
	std::vector<double> white;
	for (int i = 0; i < 10000; ++i) white.push_back(n01(rng));
	const auto tw = correlationTime({white}, dt);
	CHECK((!tw || *tw < 2 * dt));
}

TEST_CASE("sim stats: heading drift between U-turns as driven, whatever the jitter of an RTK track's heading", "[sim]")
{
	// A serpentine of 20 m corridors and half-circle U-turns (radius 1.25 m) at 0.5 m/s, 3.4 Hz.
	// The odometry over-rotates every heading change by 1.2 and drifts 0.3 deg/m (no noise).
	// The "RTK" ground truth holds its fix for 1-4 frames at random (as rh_run1's fixes update
	// irregularly) with 2 cm noise, and its heading is the importer's: the direction of motion
	// over 1 m, which then jitters by degrees from frame to frame.
	const double dt = 1 / 3.4, v = 0.5, r = 1.25, len = 20, drift = 0.3 * M_PI / 180;
	std::vector<double> px, py, ph;	 // the true path, sampled every frame
	{
		double x = 0, y = 0, h = 0, s = 0;
		for (int c = 0; c < 8; ++c)
		{
			for (; s < len; s += v * dt) px.push_back(x + std::cos(h) * s), py.push_back(y + std::sin(h) * s), ph.push_back(h);
			x += std::cos(h) * len, y += std::sin(h) * len;
			if (c == 7) break;	// 8 corridors, 7 U-turns
			const double side = c % 2 ? -1 : 1;	// left, right, left, ...
			const double cx = x - std::sin(h) * side * r, cy = y + std::cos(h) * side * r;
			for (double a = 0; a < M_PI; a += v * dt / r)
			{
				const double hh = h + side * a;
				px.push_back(cx + std::sin(hh) * side * r), py.push_back(cy - std::cos(hh) * side * r), ph.push_back(hh);
			}
			x = 2 * cx - x, y = 2 * cy - y, h += side * M_PI, s = 0;
		}
	}
	StatsRecording rec;
	rec.name = "synthetic";
	std::mt19937_64 rng(3);
	std::normal_distribution<double> n01(0, 1);
	std::uniform_int_distribution<int> hold(1, 4);
	double ox = 0, oy = 0, oh = 0, fx = px[0], fy = py[0];
	for (std::size_t i = 0, next = 0; i < px.size(); ++i)
	{
		if (i > 0)
		{
			const double ds = std::hypot(px[i] - px[i - 1], py[i] - py[i - 1]);
			oh += 1.2 * (ph[i] - ph[i - 1]) + drift * ds;
			ox += std::cos(oh) * ds, oy += std::sin(oh) * ds;
		}
		if (i >= next) fx = px[i] + 0.02 * n01(rng), fy = py[i] + 0.02 * n01(rng), next = i + std::size_t(hold(rng));
		rec.t.push_back(double(i) * dt), rec.x.push_back(fx), rec.y.push_back(fy);
		rec.odomX.push_back(ox), rec.odomY.push_back(oy), rec.odomYaw.push_back(oh);
		rec.hasGps.push_back(0), rec.gpsX.push_back(0), rec.gpsY.push_back(0), rec.scans.emplace_back();
	}
	rec.yaw = spf::computeTrackHeading(rec.t, rec.x, rec.y).yaw;
	const auto stats = computeRecordingStats(rec);
	REQUIRE(stats.turns.size() == 7);
	CHECK(stats.find("turn_ratio_median")->value.value() == Approx(1.2).margin(0.02));
	REQUIRE(stats.stretches.size() >= 6);
	CHECK(stats.find("heading_drift_deg_per_m")->value.value() == Approx(0.3).epsilon(0.1));
	CHECK(stats.find("heading_walk_deg_per_sqrt_m")->value.value() < 0.3);	// no random walk
	// The importer's per-frame heading of this track jitters by degrees: taken at a stretch's
	// two ends alone it would be the figure.
	double jitter = 0;
	for (std::size_t i = 1; i < rec.size(); ++i) jitter = std::max(jitter, std::abs(std::remainder(rec.yaw[i] - ph[i], 2 * M_PI)));
	CHECK(jitter > 3 * M_PI / 180);
}

TEST_CASE("spf sim stats: riseholme-lidar seed 1 within 20 % of the real traverse, its error models as configured", "[sim]")
{
	namespace fs = std::filesystem;
	const fs::path dir = spf::test::scratchDir() / "test-sim";
	fs::create_directories(dir);
	const std::string src = SPF_SOURCE_DIR, json = (dir / "stats.json").string(), log = (dir / "stats.log").string();
	const int rc = test::runCli("sim stats --real " + src + "/data/riseholme-run1/run1_gps-gm_seed11.rawlog --real-gt " + src +
			"/data/riseholme-run1/ground_truth.tum --survey " + src + "/maps/riseholme/riseholme_poles_trunk.geojson" +
			" --scenario " + src + "/cfg/sim/riseholme-lidar.yaml --seeds 1 --json " + json,
		log);
	INFO(test::readFile(log));
	REQUIRE(rc == 0);
	std::ifstream in(json);
	const auto j = nlohmann::json::parse(in);
	// The three heading-drift figures are one draw of a random walk (seed-to-seed std 0.11
	// deg/m, 0.26 deg/sqrt(m) and 21 deg over seeds 1-10, larger than the tolerance): their
	// 10-seed means are in docs/simulator.md; every other statistic holds for this one seed.
	const std::set<std::string> randomWalk{"heading_drift_deg_per_m", "heading_walk_deg_per_sqrt_m", "heading_error_end_deg"};
	int compared = 0;
	for (const auto& r : j["rows"])
	{
		if (!r["compared"].get<bool>() || randomWalk.count(r["key"].get<std::string>())) continue;
		INFO(r["key"].get<std::string>());
		REQUIRE(r["relative"].is_number());
		CHECK(std::abs(r["relative"].get<double>()) <= 0.2);
		++compared;
	}
	CHECK(compared == 14);
	// The simulated output carries the configured odometry errors: U-turns over-rotated by
	// heading_scale_error 0.18 (the drift and turn noise move single turns by a few percent),
	// translation scaled by 1 + scale_error (0.05; slip adds its noise).
	const auto& s = j["simulated"][0]["stats"];
	CHECK(s["turn_ratio_median"].get<double>() == Approx(1.18).margin(0.03));
	CHECK(s["translation_scale"].get<double>() == Approx(1.05).margin(0.01));
	CHECK(s["turns"].get<double>() == 10);
	CHECK(j["real"][0]["stats"]["turns"].get<double>() == 10);	 // the ten U-turns of rh_run1
}
