// --odom-yaw-offset auto: the odometry's heading offset measured on the track, rounded to a
// multiple of 90 deg when the evidence is clear, refused otherwise.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "SyntheticDataset.h"
#include "libspf/io/DatasetImporter.h"

using namespace spf;

namespace
{
// A drive of n frames 0.15 m apart along a gentle curve, odometry heading = direction of
// motion + offset (+ Gaussian heading noise of sigma noiseDeg).
std::vector<DatasetFrame> drive(std::size_t n, double offsetDeg, double noiseDeg = 0, unsigned seed = 1)
{
	std::mt19937 rng(seed);
	std::normal_distribution<double> noise(0.0, noiseDeg * M_PI / 180);
	std::vector<DatasetFrame> frames;
	double x = 0, y = 0, dir = 0.3;
	for (std::size_t i = 0; i < n; ++i)
	{
		DatasetFrame f;
		f.index = static_cast<long long>(i);
		f.odomX = x, f.odomY = y;
		const double yaw = dir + offsetDeg * M_PI / 180 + (noiseDeg > 0 ? noise(rng) : 0.0);
		f.odomQz = std::sin(yaw / 2), f.odomQw = std::cos(yaw / 2);
		frames.push_back(f);
		x += 0.15 * std::cos(dir), y += 0.15 * std::sin(dir);
		dir += 0.01;
	}
	return frames;
}
}  // namespace

TEST_CASE("odomYawCheck: the multiple of 90 deg that turns the odometry's heading onto its motion", "[io]")
{
	for (const double offset : {0.0, 90.0, 180.0, -90.0})
	{
		INFO("offset " << offset);
		// The heading is offset by `offset`: the motion is at -offset from the heading.
		const auto e = odomYawCheck(drive(60, -offset, 5.0));
		CHECK(e.clear);
		CHECK(e.nearest90 == Approx(offset == 180.0 ? 180.0 : offset));
		CHECK(std::abs(e.median - offset) < 3.0);
		CHECK(e.spread < 8.0);
		CHECK(e.steps == 29);  // 60 frames 0.15 m apart: a step of at least 0.2 m every second frame
	}
	// A small true offset (a mount 7 deg off) rounds to 0.
	const auto small = odomYawCheck(drive(60, -7.0));
	CHECK(small.clear);
	CHECK(small.nearest90 == 0.0);
	CHECK(small.median == Approx(7.0).margin(0.5));
}

TEST_CASE("odomYawCheck: unclear evidence is not clear", "[io]")
{
	// Too little travel: 5 steps of 0.2 m.
	const auto shortDrive = odomYawCheck(drive(12, 0.0));
	CHECK(shortDrive.steps < 10);
	CHECK_FALSE(shortDrive.clear);
	// Standing still: no step.
	auto still = drive(1, 0.0);
	still.resize(30, still.front());
	CHECK(odomYawCheck(still).steps == 0);
	CHECK_FALSE(odomYawCheck(still).clear);
	// Headings unrelated to the motion (45 deg between two multiples of 90, or noise).
	CHECK_FALSE(odomYawCheck(drive(60, 45.0)).clear);
	CHECK_FALSE(odomYawCheck(drive(60, 0.0, 80.0)).clear);
}

TEST_CASE("spf import: --odom-yaw-offset auto is the default, says what it applied, refuses unclear tracks", "[io]")
{
	// The L-shaped drive: odometry in a frame rotated by 30 deg, its heading along the motion.
	auto d = spf::test::lShapedDataset("yaw-auto", 20, 5, 20);
	d.write();
	const std::string out = d.dir + "/out.rawlog";
	auto r = spf::test::runCli("import " + d.dir + " -o " + out);
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("odometry heading offset: 0.0 deg applied (auto: median (motion direction - odometry heading)") !=
		  std::string::npos);

	// The same drive with the odometry's x axis pointing backwards: auto applies 180.
	for (auto& f : d.frames) f.odomYaw += M_PI;
	d.write();
	r = spf::test::runCli("import " + d.dir + " -o " + out);
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("odometry heading offset: 180.0 deg applied (auto:") != std::string::npos);
	CHECK(r.out.find("WARNING") == std::string::npos);	// after the offset, it drives forwards
	// An explicit offset is applied as given, and said so.
	r = spf::test::runCli("import " + d.dir + " -o " + out + " --odom-yaw-offset 0");
	CHECK(r.exitCode == 0);
	CHECK(r.out.find("odometry heading offset: 0.0 deg applied (--odom-yaw-offset)") != std::string::npos);

	// A robot that hardly moves: refused, with the way out.
	auto still = spf::test::lShapedDataset("yaw-still", 3, 20, 3);
	still.write();
	r = spf::test::runCli("import " + still.dir + " -o " + still.dir + "/out.rawlog");
	CHECK(r.exitCode == 1);
	CHECK(r.err.find("--odom-yaw-offset auto: the odometry's heading offset is not clear") != std::string::npos);
	CHECK(r.err.find("give --odom-yaw-offset DEG") != std::string::npos);
	CHECK_FALSE(std::filesystem::exists(still.dir + "/out.rawlog"));
	CHECK(spf::test::runCli("import " + still.dir + " -o " + still.dir + "/out.rawlog --odom-yaw-offset 0").exitCode == 0);
}

TEST_CASE("spf import rh_run1: auto applies 180 deg to the real traverse", "[io][real]")
{
	const std::filesystem::path run = std::filesystem::path(SPF_SOURCE_DIR) / ".." / "shared" / "data" / "riseholme" / "rh_run1";
	if (!std::filesystem::exists(run / "data.csv"))
	{
		WARN("the real traverse is not beside the repository (" << run.string() << "): not checked");
		return;
	}
	const auto r = spf::test::runCli("import " + run.string() + " -o " + spf::test::scratchPath("rh.rawlog"));
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("odometry heading offset: 180.0 deg applied (auto:") != std::string::npos);
}
