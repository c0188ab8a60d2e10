#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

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
	auto grid = std::make_shared<mrpt::maps::COccupancyGridMap2D>(spf::buildOccupancyGrid(frames, run().gt, {}));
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
	CHECK(a.maxParticles <= 5000);
	CHECK(a.minParticles >= 100);
	CHECK(a.minParticles < 5000);  // KLD shrank the set once converged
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
