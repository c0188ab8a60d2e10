#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sys/wait.h>

#include "SyntheticRun.h"
#include "libspf/baseline/AmclBaseline.h"
#include "libspf/baseline/GpsBaseline.h"
#include "libspf/baseline/OccupancyGridBuilder.h"
#include "libspf/core/Error.h"
#include "libspf/eval/TrajectoryEvaluation.h"
#include "tests/support/TempPath.h"

namespace
{
std::string tempPath(const std::string& name) { return spf::test::scratchPath("baseline_") + name; }

const spf::test::SyntheticRun& run()
{
	static const spf::test::SyntheticRun r = spf::test::writeSyntheticRun(tempPath("yard"));
	return r;
}

int runCli(const std::string& args, std::string* output = nullptr)
{
	const std::string cmd = std::string(SPF_CLI) + " " + args + " 2>&1";
	std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), &pclose);
	std::string out;
	std::array<char, 4096> buf{};
	while (std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
	if (output) *output = out;
	return WEXITSTATUS(pclose(p.release()));
}

double rmseFrom(const std::vector<spf::TumPose>& gt, const std::vector<spf::TumPose>& est, double fromStamp)
{
	std::vector<spf::TumPose> tail;
	for (const auto& p : est)
		if (p.t >= fromStamp) tail.push_back(p);
	return spf::eval::evaluateTrajectories(gt, tail, {}).apeTranslation.rmse;
}
}  // namespace

TEST_CASE("GPS baseline: the fixes in the map frame, heading from motion", "[baseline]")
{
	const auto frames = spf::readRawlogFrames(run().rawlog);
	const auto r = spf::gpsBaseline(frames, run().origin);
	REQUIRE(r.trajectory.size() == run().gpsLocal.size());
	CHECK(r.withoutFix == 0);
	for (std::size_t i = 0; i < r.trajectory.size(); ++i)
	{
		CHECK(r.trajectory[i].t == Approx(run().gpsLocal[i].t));
		CHECK(r.trajectory[i].x == Approx(run().gpsLocal[i].x).margin(1e-3));
		CHECK(r.trajectory[i].y == Approx(run().gpsLocal[i].y).margin(1e-3));
		CHECK(r.sigma[i] == Approx(run().gpsSigma).margin(1e-6));
	}
	CHECK(r.trajectory[10].yaw() == Approx(0.0).margin(1e-3));	 // driving east
	CHECK(r.trajectory.back().yaw() == Approx(M_PI).margin(1e-3));	// driving west at the end
	// The known offset (0.5, -0.3) is the APE.
	CHECK(spf::eval::evaluateTrajectories(run().gt, r.trajectory, {}).apeTranslation.mean ==
		  Approx(std::hypot(0.5, 0.3)).margin(1e-3));
	// A rawlog without GPS is an error.
	std::vector<spf::RawlogFrame> noGps = frames;
	for (auto& f : noGps) f.gps.reset();
	CHECK_THROWS_AS(spf::gpsBaseline(noGps, run().origin), spf::Error);
}

TEST_CASE("grid map from scans at known poses: walls occupied, the driven path free", "[baseline]")
{
	const auto frames = spf::readRawlogFrames(run().rawlog);
	spf::GridBuildReport rep;
	const auto grid = spf::buildOccupancyGrid(frames, run().gt, {}, &rep);
	CHECK(rep.scans == run().gt.size());
	CHECK(rep.inserted == run().gt.size());
	// MRPT cells hold p(free).
	CHECK(grid.getPos(10.0f, -0.025f) < 0.3f);  // south wall (y = 0: the cell just below)
	// Each pillar (0.4 m box) shows as occupied cells within its footprint.
	for (auto [cx, cy] : std::vector<std::array<float, 2>>{{4, 5}, {9, 2}, {13, 8}, {16, 4.5f}, {6.5f, 8.5f}})
	{
		float minFree = 1;
		for (float dx = -0.2f; dx <= 0.2f; dx += 0.025f)
			for (float dy = -0.2f; dy <= 0.2f; dy += 0.025f) minFree = std::min(minFree, grid.getPos(cx + dx, cy + dy));
		CHECK(minFree < 0.1f);
	}
	CHECK(std::min(grid.getPos(9.975f, 5.0f), grid.getPos(10.025f, 5.0f)) < 0.3f);  // the inner wall x = 10
	CHECK(grid.getPos(10.0f, 2.5f) > 0.7f);	 // on the path
	CHECK(grid.getPos(12.0f, 5.0f) > 0.7f);	 // open yard

	spf::GridInfo info;
	info.origin = run().origin;
	info.sourceRawlog = run().rawlog;
	spf::saveGridDirectory(tempPath("grid"), grid, info);
	spf::GridInfo back;
	const auto loaded = spf::loadGridDirectory(tempPath("grid"), &back);
	CHECK(loaded->getSizeX() == grid.getSizeX());
	CHECK(loaded->getPos(10.0f, -0.025f) == grid.getPos(10.0f, -0.025f));
	REQUIRE(back.origin);
	CHECK(back.origin->latDeg() == run().origin.latDeg());
	CHECK(std::ifstream(tempPath("grid") + "/grid.png").good());
	CHECK_THROWS_AS(spf::loadGridDirectory(tempPath("nogrid")), spf::Error);

	// Scans without a pose at their time are not used.
	std::vector<spf::TumPose> late = run().gt;
	for (auto& p : late) p.t += 100;
	CHECK_THROWS_AS(spf::buildOccupancyGrid(frames, late, {}), spf::Error);
}

TEST_CASE("AMCL baseline: converges from the GPS fix, deterministic per seed", "[baseline]")
{
	const auto frames = spf::readRawlogFrames(run().rawlog);
	const auto grid = spf::buildOccupancyGrid(frames, run().gt, {});
	spf::AmclOptions o;
	o.origin = run().origin;
	o.seed = 5;
	const auto a = spf::runAmcl(grid, frames, o);
	// Default: start once the GPS track is 8 m from its first fix (0.1 m per frame, fixes every
	// 2nd frame: frame 80 is 8 m within rounding, so frame 82), heading of that chord (east),
	// position of that fix: GT (10.2, 2.5) + (0.5, -0.3).
	REQUIRE(a.trajectory.size() == frames.size() - 82);
	CHECK(a.initSigma == Approx(run().gpsSigma).margin(1e-6));
	CHECK(a.initX == Approx(10.7).margin(1e-3));
	CHECK(a.initY == Approx(2.2).margin(1e-3));
	REQUIRE(a.initYawDeg);
	CHECK(*a.initYawDeg == Approx(0.0).margin(1e-6));
	CHECK(*a.initYawSigmaDeg == Approx(std::atan2(2 * 0.8, 8.2) * 180 / M_PI));
	CHECK(a.maxParticles == 2000);	// nav2_amcl starts with max_particles
	CHECK(a.minParticles >= 500);
	CHECK(a.minParticles < 2000);  // KLD shrank the set once converged
	// After the first 10 m of travel the estimate is on the GT.
	const double settled = run().gt[100].t;
	const double rmse = rmseFrom(run().gt, a.trajectory, settled);
	INFO("AMCL RMSE after 10 m: " << rmse);
	CHECK(rmse < 0.25);

	const auto b = spf::runAmcl(grid, frames, o);
	REQUIRE(b.trajectory.size() == a.trajectory.size());
	bool identical = true;
	for (std::size_t i = 0; i < a.trajectory.size(); ++i)
		identical = identical && a.trajectory[i].x == b.trajectory[i].x && a.trajectory[i].y == b.trajectory[i].y &&
					a.trajectory[i].qz == b.trajectory[i].qz;
	CHECK(identical);
	o.seed = 6;
	const auto c = spf::runAmcl(grid, frames, o);
	bool differs = false;
	for (std::size_t i = 0; i < c.trajectory.size(); ++i) differs = differs || c.trajectory[i].x != a.trajectory[i].x;
	CHECK(differs);

	// From the first fix with an unknown heading.
	o.gpsHeadingDistance = 0;
	const auto d = spf::runAmcl(grid, frames, o);
	REQUIRE(d.trajectory.size() == frames.size());
	CHECK(d.initX == Approx(2.5).margin(1e-3));	 // first fix: GT (2, 2.5) + (0.5, -0.3)
	CHECK_FALSE(d.initYawDeg);
	INFO("AMCL RMSE after 10 m, uniform initial heading: " << rmseFrom(run().gt, d.trajectory, settled));
	CHECK(rmseFrom(run().gt, d.trajectory, settled) < 0.25);

	spf::AmclOptions noOrigin;
	CHECK_THROWS_AS(spf::runAmcl(grid, frames, noOrigin), spf::Error);
}

TEST_CASE("AMCL baseline: known start, resample interval, recovery, AMCL + GNSS", "[baseline][amcl]")
{
	const auto frames = spf::readRawlogFrames(run().rawlog);
	const auto grid = spf::buildOccupancyGrid(frames, run().gt, {});
	const double settled = run().gt[100].t;

	// Known start (amcl's initial_pose) at the first GT pose: tracks from the first frame.
	spf::AmclOptions o;
	o.init = spf::AmclOptions::Init::Pose;
	o.poseX = run().gt[0].x;
	o.poseY = run().gt[0].y;
	o.poseYawDeg = 0;
	o.seed = 2;
	const auto known = spf::runAmcl(grid, frames, o);
	REQUIRE(known.trajectory.size() == frames.size());
	CHECK(known.initX == o.poseX);
	CHECK(rmseFrom(run().gt, known.trajectory, 0.0) < 0.2);
	CHECK(known.resamplings == known.updates);	// nav2: resample_interval 1

	// ROS 1 defaults: resampling every second update, 100..5000 particles.
	spf::AmclOptions r1 = spf::AmclOptions::ros1();
	r1.init = o.init;
	r1.poseX = o.poseX;
	r1.poseY = o.poseY;
	const auto ros1 = spf::runAmcl(grid, frames, r1);
	CHECK(ros1.resamplings == ros1.updates / 2);
	CHECK(ros1.maxParticles == 5000);
	CHECK(rmseFrom(run().gt, ros1.trajectory, settled) < 0.25);

	// A confident start at a wrong place: without recovery amcl has no way back and draws no
	// random particle; with recovery_alpha_slow / fast (the values of amcl's example
	// configurations) the falling weights make it inject random particles over the free cells.
	// (With amcl's flat likelihood field, 1 + sum pz^3, they are few -- 28 on this run -- and
	// do not take over within the 30 m of this yard.)
	spf::AmclOptions wrong = o;
	wrong.poseX = 12.0;	 // on the return leg, facing west, while the robot starts at (2, 2.5) facing east
	wrong.poseY = 7.5;
	wrong.poseYawDeg = 180;
	wrong.poseSigmaX = wrong.poseSigmaY = 0.2;
	const auto lost = spf::runAmcl(grid, frames, wrong);
	CHECK(lost.randomParticles == 0);
	const double lostRmse = rmseFrom(run().gt, lost.trajectory, run().gt[300].t);
	INFO("after 30 m without recovery: " << lostRmse << " m");
	CHECK(lostRmse > 1.0);
	wrong.recoveryAlphaSlow = 0.001;
	wrong.recoveryAlphaFast = 0.1;
	const auto recovering = spf::runAmcl(grid, frames, wrong);
	CHECK(recovering.randomParticles > 0);
	o.recoveryAlphaSlow = 0.001;
	o.recoveryAlphaFast = 0.1;
	const auto tracking = spf::runAmcl(grid, frames, o);  // the right start: (almost) no injection
	CHECK(tracking.randomParticles < recovering.randomParticles);
	CHECK(rmseFrom(run().gt, tracking.trajectory, 0.0) < 0.2);
	o.recoveryAlphaSlow = o.recoveryAlphaFast = 0;

	// AMCL + GNSS with an uninformative laser (z_hit 0): the estimate follows the GPS, which is
	// offset from the GT by (0.5, -0.3).
	spf::AmclOptions g = o;
	g.gnss = true;
	g.origin = run().origin;
	g.laser.zHit = 0;
	const auto gnss = spf::runAmcl(grid, frames, g);
	CHECK(gnss.gnssUpdates > 0);
	CHECK(gnss.gnssUpdates <= gnss.updates);
	double ex = 0, ey = 0;
	std::size_t n = 0;
	for (const auto& p : gnss.trajectory)
	{
		if (p.t < settled) continue;
		const auto it = std::lower_bound(
			run().gt.begin(), run().gt.end(), p.t, [](const spf::TumPose& a, double t) { return a.t < t - 1e-6; });
		ex += p.x - it->x;
		ey += p.y - it->y;
		++n;
	}
	INFO("mean offset from GT with GNSS only: " << ex / n << ", " << ey / n);
	CHECK(ex / n == Approx(0.5).margin(0.15));
	CHECK(ey / n == Approx(-0.3).margin(0.15));
	g.origin.reset();
	CHECK_THROWS_AS(spf::runAmcl(grid, frames, g), spf::Error);
}

TEST_CASE("spf gridmap build, spf baseline amcl and gps from the command line", "[baseline][cli]")
{
	const auto& r = run();
	std::string out;
	REQUIRE(runCli(
				"gridmap build --rawlog " + r.rawlog + " --poses " + r.gtTum + " --origin 53.268,-0.524,10 -o " +
					tempPath("cli_grid"),
				&out) == 0);
	CHECK(out.find("inserted") != std::string::npos);
	INFO(out);
	REQUIRE(runCli(
				"baseline amcl --grid " + tempPath("cli_grid") + " --rawlog " + r.rawlog + " --seed 3 -o " +
					tempPath("cli_amcl"),
				&out) == 0);
	const auto amcl = spf::readTum(tempPath("cli_amcl") + "/trajectory.tum");
	CHECK(amcl.size() == r.gt.size() - 82);
	nlohmann::json j;
	std::ifstream(tempPath("cli_amcl") + "/summary.json") >> j;
	CHECK(j["seed"] == 3);
	CHECK(j["init"]["mode"] == "gps");
	CHECK(j["method"] == "amcl");
	CHECK(j["grid_share_of_scans"] == 1.0);	 // mapped from this very recording, and it says so
	CHECK(j["grid_mapped_from"].get<std::string>().find("the same recording") == 0);
	CHECK(j["parameters"]["max_particles"] == 2000);
	CHECK(out.find("start: from the GPS") != std::string::npos);

	// Known start, ROS 1 defaults with one override, AMCL + GNSS.
	REQUIRE(runCli(
				"baseline amcl --grid " + tempPath("cli_grid") + " --rawlog " + r.rawlog +
					" --init-pose 2,2.5,0,0.3,0.3,10 --defaults ros1 --max-beams 20 --gnss -o " + tempPath("cli_amcl2"),
				&out) == 0);
	std::ifstream(tempPath("cli_amcl2") + "/summary.json") >> j;
	CHECK(j["method"] == "amcl+gnss");
	CHECK(j["init"]["mode"] == "pose");
	CHECK(j["parameters"]["max_particles"] == 5000);
	CHECK(j["parameters"]["max_beams"] == 20);
	CHECK(j["parameters"]["z_hit"] == 0.95);
	CHECK(j["gnss_updates"].get<int>() > 0);
	CHECK(out.find("start: from a known pose (--init-pose): (2.00, 2.50, 0.0 deg) +- (0.30, 0.30 m, 10.0 deg)") !=
		  std::string::npos);
	CHECK(spf::readTum(tempPath("cli_amcl2") + "/trajectory.tum").size() == r.gt.size());
	CHECK(runCli("baseline amcl --grid " + tempPath("cli_grid") + " --rawlog " + r.rawlog + " --init-pose 1,2 -o x", &out) != 0);
	CHECK(runCli("baseline amcl --grid " + tempPath("cli_grid") + " --rawlog " + r.rawlog + " --defaults ros2 -o x", &out) == 1);
	CHECK(out.find("--defaults") != std::string::npos);
	REQUIRE(runCli(
				"baseline gps --rawlog " + r.rawlog + " --origin 53.268,-0.524,10 -o " + tempPath("cli_gps"), &out) ==
			0);
	CHECK(spf::readTum(tempPath("cli_gps") + "/trajectory.tum").size() == r.gpsLocal.size());

	// Errors: no frame reference, missing grid, bad origin, truncated rawlog.
	CHECK(runCli("baseline gps --rawlog " + r.rawlog + " -o " + tempPath("x"), &out) == 1);
	CHECK(out.find("--origin") != std::string::npos);
	CHECK(runCli("baseline amcl --grid " + tempPath("nogrid") + " --rawlog " + r.rawlog + " -o " + tempPath("x"), &out) == 1);
	CHECK(out.find("grid.bin.gz") != std::string::npos);
	CHECK(runCli("baseline gps --rawlog " + r.rawlog + " --origin 95,0 -o " + tempPath("x"), &out) == 1);
	CHECK(runCli("baseline gps --rawlog " + tempPath("missing.rawlog") + " --origin 1,2 -o " + tempPath("x"), &out) == 1);
	CHECK(out.find("missing.rawlog") != std::string::npos);
}

TEST_CASE("spf bench amcl: our filter and AMCL timed side by side on the bundled traverse", "[baseline][cli]")
{
	const std::string data = std::string(SPF_SOURCE_DIR) + "/data/riseholme-run1/";
	const std::string map = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme.spfmap";
	std::string out;
	REQUIRE(runCli(
				"gridmap build --rawlog " + data + "run1_gps-gm_seed11.rawlog --poses " + data +
					"ground_truth.tum --map " + map + " -o " + tempPath("rh_grid"),
				&out) == 0);
	INFO(out);
	const std::string json = tempPath("bench.json");
	REQUIRE(runCli(
				"bench amcl --map " + map + " --rawlog " + data + "run1_gps-gm_seed11.rawlog --config " +
					std::string(SPF_SOURCE_DIR) + "/cfg/riseholme.yaml --grid " + tempPath("rh_grid") +
					" --seed 3 --max-frames 120 --no-target --json " + json,
				&out) == 0);
	CHECK(out.find("our filter") != std::string::npos);
	CHECK(out.find("AMCL (nav2)") != std::string::npos);
	CHECK(out.find("CPU time ratio our filter / AMCL") != std::string::npos);
	nlohmann::json j;
	std::ifstream(json) >> j;
	CHECK(j["ours"]["updates"].get<int>() > 0);
	CHECK(j["ours"]["updates"].get<int>() <= 120);
	CHECK(j["amcl"]["updates"].get<int>() > 0);
	CHECK(j["amcl"]["mean_particles"].get<double>() <= 2000);
	CHECK(j["amcl"]["particle_updates"].get<double>() ==
		  Approx(j["amcl"]["mean_particles"].get<double>() * j["amcl"]["updates"].get<double>()));
	CHECK(j["cpu_ratio"].get<double>() ==
		  Approx(j["ours"]["cpu_s"].get<double>() / j["amcl"]["cpu_s"].get<double>()));
	CHECK(j["target_met"].get<bool>() == (j["cpu_ratio"].get<double>() <= 1.0));
	CHECK(j["amcl_start"] == "gps");
}
