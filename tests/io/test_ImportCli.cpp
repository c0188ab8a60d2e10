#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>

#include "SyntheticDataset.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/obs/GpsFix.h"
#include "tests/support/RawlogContents.h"
#include "libspf/map/CSemanticWallMap.h"
#include "tests/support/TempPath.h"

using namespace spf::test;

namespace
{
const std::string kOrigin = "--origin 53.2681,-0.5244";

// The synthetic drives are too short for --odom-yaw-offset auto (test_OdomYawAuto.cpp): their
// odometry heading is along the motion, given as 0 unless the test sets it.
CliResult importCli(const SyntheticDataset& d, const std::string& extra = "")
{
	const std::string yaw = extra.find("--odom-yaw-offset") == std::string::npos ? " --odom-yaw-offset 0" : "";
	return runCli("import " + quote(d.dir) + " -o " + quote(d.dir + "/out.rawlog") + yaw + " " + extra);
}

// A bad-input case: non-zero exit, "error: <file>:<line>: ..." on stderr, no rawlog left.
void requireError(const CliResult& r, const std::string& expected)
{
	INFO("stderr: " << r.err);
	CHECK(r.exitCode != 0);
	CHECK(r.err.find("error: ") != std::string::npos);
	CHECK(r.err.find(expected) != std::string::npos);
}

SyntheticDataset freshDataset(const std::string& name)
{
	auto d = lShapedDataset(name, 4, 2, 4);
	d.write();
	return d;
}
}  // namespace

TEST_CASE("spf import: a good folder imports with a summary", "[io]")
{
	auto d = freshDataset("cli_good");
	const auto r = importCli(d, kOrigin + " --gt " + quote(d.dir + "/gt.tum") + " --gps-noise iid:2.0 --seed 3");
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("frames: 10 written of 10 rows") != std::string::npos);
	CHECK(r.out.find("LIDAR scans 10, ODOMETRY 10, GPS fixes 10, CAMERA 0") != std::string::npos);
	CHECK(r.out.find("timestamps: synthesised") != std::string::npos);
	CHECK(r.out.find("skipped: 0") != std::string::npos);
	CHECK(r.out.find("time: ") != std::string::npos);
	CHECK(r.err.find("import: 10/10 frames") != std::string::npos);
	// Absent images are reported once, not per frame.
	const auto first = r.out.find("no images");
	REQUIRE(first != std::string::npos);
	CHECK(r.out.find("no images", first + 1) == std::string::npos);
	CHECK(r.err.find("image") == std::string::npos);  // no per-frame warnings on stderr either
	CHECK(fs::exists(d.dir + "/out.rawlog"));
	CHECK_FALSE(fs::exists(d.dir + "/out.rawlog.partial"));
}

TEST_CASE("spf import: bad input fails with file and line", "[io]")
{
	SECTION("missing column")
	{
		auto d = freshDataset("bad_column");
		d.replaceCsvLine(1, std::regex_replace(d.csvLine(1), std::regex("latitude,"), "lat,"));
		requireError(importCli(d), "data.csv:1: missing column 'latitude'");
		// Problems of the whole file are fatal even with --skip-bad.
		requireError(importCli(d, "--skip-bad"), "data.csv:1: missing column 'latitude'");
	}
	SECTION("malformed line (too few fields)")
	{
		auto d = freshDataset("bad_fields");
		d.replaceCsvLine(4, "103,rgb/x.png,depth/x.png,lidar/lidar_00103.csv,53.2");
		requireError(importCli(d), "data.csv:4: expected 14 fields, found 5");
	}
	SECTION("malformed number")
	{
		auto d = freshDataset("bad_number");
		d.replaceCsvLine(3, std::regex_replace(d.csvLine(3), std::regex(",53\\."), ",5x3."));
		requireError(importCli(d), "data.csv:3: column 'latitude': not a number: '5x3.");
	}
	SECTION("NaN value")
	{
		auto d = freshDataset("bad_nan");
		d.setCsvField(5, 6, "nan");  // odom_pos_x
		requireError(importCli(d), "data.csv:5: column 'odom_pos_x': non-finite value 'nan'");
	}
	SECTION("missing LiDAR file")
	{
		auto d = freshDataset("bad_missing_lidar");
		fs::remove(d.dir + "/lidar/lidar_00102.csv");
		requireError(importCli(d), "lidar_00102.csv: missing LiDAR file (data.csv line 4)");
	}
	SECTION("truncated LiDAR file")
	{
		auto d = freshDataset("bad_truncated_lidar");
		writeLidarCsv(d.dir + "/lidar/lidar_00104.csv", 600);
		requireError(importCli(d), "lidar_00104.csv:608: truncated scan");
	}
	SECTION("empty folder")
	{
		const std::string dir = spf::test::scratchPath("synthetic/empty_folder");
		fs::remove_all(dir);
		fs::create_directories(dir);
		requireError(runCli("import " + quote(dir) + " -o " + quote(dir + "/x.rawlog")), "no data.csv");
		requireError(runCli("import " + quote(dir) + " -o " + quote(dir + "/x.rawlog") + " --skip-bad"), "no data.csv");
		CHECK_FALSE(fs::exists(dir + "/x.rawlog"));
	}
	SECTION("header only / empty data.csv / no folder")
	{
		auto d = freshDataset("bad_header_only");
		const auto header = d.csvLine(1);
		std::ofstream(d.csvPath()) << header << "\n";
		requireError(importCli(d), "data.csv:1: no frames (header only)");
		std::ofstream(d.csvPath()) << "";
		requireError(importCli(d), "data.csv: empty file");
		requireError(runCli("import /nonexistent/folder -o /tmp/x.rawlog"), "/nonexistent/folder: not a dataset folder");
	}
	SECTION("bad options")
	{
		auto d = freshDataset("bad_options");
		requireError(importCli(d, "--gps-noise iid:abc"), "not a finite number");
		requireError(importCli(d, "--gt " + quote(d.dir + "/gt.tum")), "need the map's local frame");
		requireError(importCli(d, "--frames 5"), "--frames needs A:B");
		requireError(importCli(d, "--lidar-pose 1,2,3"), "--lidar-pose needs");
		requireError(importCli(d, "--gps-bias-tau 10"), "apply to --gps-noise gm only");
		requireError(importCli(d, "--origin 95,0"), "invalid georeference origin");
	}
	// No partial output under the requested name after a failure.
	auto d = freshDataset("bad_no_output");
	fs::remove(d.dir + "/lidar/lidar_00105.csv");
	requireError(importCli(d), "missing LiDAR file");
	CHECK_FALSE(fs::exists(d.dir + "/out.rawlog"));
	CHECK_FALSE(fs::exists(d.dir + "/out.rawlog.partial"));
}

TEST_CASE("spf import --skip-bad: every skipped frame counted by reason", "[io]")
{
	auto d = freshDataset("skip_bad");	// frames 100..109, data.csv lines 2..11
	d.replaceCsvLine(3, "101,garbage");	// malformed
	d.setCsvField(4, 8, "inf");	// odom_pos_z
	d.setCsvField(6, 12, "0.5");  // odom_orient_w: quaternion not normalised
	fs::remove(d.dir + "/lidar/lidar_00105.csv");
	writeLidarCsv(d.dir + "/lidar/lidar_00107.csv", 300);
	fs::create_directories(d.dir + "/depth");
	fs::create_directories(d.dir + "/masks");
	std::ofstream(d.dir + "/depth/depth_00108.png") << "not a png";
	// Frame 109: a good depth image but an instance mask of another size.
	REQUIRE(cv::imwrite(d.dir + "/depth/depth_00109.png", cv::Mat(480, 848, CV_16UC1, cv::Scalar(900))));
	REQUIRE(cv::imwrite(d.dir + "/masks/mask_00109.png", cv::Mat(10, 10, CV_8UC1, cv::Scalar(1))));
	const auto r = importCli(d, "--skip-bad " + kOrigin + " --gt " + quote(d.dir + "/gt.tum"));
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("frames: 3 written of 10 rows") != std::string::npos);
	CHECK(r.out.find("skipped: 7") != std::string::npos);
	CHECK(r.out.find("malformed line: 1 (data.csv lines 3)") != std::string::npos);
	CHECK(r.out.find("non-finite value: 1 (data.csv lines 4)") != std::string::npos);
	CHECK(r.out.find("invalid value: 1 (data.csv lines 6)") != std::string::npos);
	CHECK(r.out.find("data.csv:6: odometry quaternion not normalised") != std::string::npos);
	CHECK(r.out.find("missing LiDAR file: 1 (data.csv lines 7)") != std::string::npos);
	CHECK(r.out.find("bad LiDAR file: 1 (data.csv lines 9)") != std::string::npos);
	CHECK(r.out.find("lidar_00107.csv:308: truncated scan") != std::string::npos);
	CHECK(r.out.find("bad image: 1 (data.csv lines 10)") != std::string::npos);
	CHECK(r.out.find("depth_00108.png: cannot decode depth image") != std::string::npos);
	CHECK(r.out.find("bad instance mask: 1 (data.csv lines 11)") != std::string::npos);
	CHECK(r.out.find("mask_00109.png: mask size differs") != std::string::npos);
	// The frames that are left: 100, 103, 106.
	const auto gt = spf::readTum(d.dir + "/gt.tum");
	REQUIRE(gt.size() == 3);
	CHECK(gt[0].t == Approx(1.0e9 + 100 / 3.4).margin(1e-6));
	CHECK(gt[1].t == Approx(1.0e9 + 103 / 3.4).margin(1e-6));
	CHECK(gt[2].t == Approx(1.0e9 + 106 / 3.4).margin(1e-6));

	// Without --skip-bad the same folder fails at the first problem.
	requireError(importCli(d, kOrigin), "data.csv:3: expected 14 fields, found 2");
	// With --skip-bad, a folder whose every frame is bad still fails: nothing to import.
	for (const char* idx : {"00100", "00103", "00106"}) fs::remove(d.dir + "/lidar/lidar_" + std::string(idx) + ".csv");
	requireError(importCli(d, "--skip-bad"), "every selected frame was bad, nothing imported");
}

TEST_CASE("spf import --map: ground truth in the map's own frame", "[io]")
{
	auto d = freshDataset("cli_map");
	// A map whose origin is 100 m east and 50 m north of the dataset's test origin.
	spf::MapGeometry g;
	const auto shifted = testOrigin().toGeodetic({100.0, 50.0, 0.0});
	g.origin = spf::GeoOrigin(shifted.lat_deg, shifted.lon_deg, 0.0);
	spf::CSemanticWallMap map(g);
	const std::string mapPath = d.dir + "/site.map";
	map.saveToFile(mapPath);

	const auto r = importCli(d, "--map " + quote(mapPath) + " --gt " + quote(d.dir + "/gt.tum"));
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("(map " + mapPath + ")") != std::string::npos);
	const auto gt = spf::readTum(d.dir + "/gt.tum");
	REQUIRE(gt.size() == d.frames.size());
	for (std::size_t k = 0; k < gt.size(); ++k)
	{
		// Same points, in a frame whose origin is (100, 50) of the test frame (tangent planes
		// 110 m apart differ by millimetres over this track).
		CHECK(gt[k].x == Approx(d.frames[k].x - 100.0).margin(0.01));
		CHECK(gt[k].y == Approx(d.frames[k].y - 50.0).margin(0.01));
	}
	requireError(importCli(d, "--map " + quote(d.dir + "/nope.map") + " --gt x.tum"), "nope.map");
	requireError(importCli(d, "--map " + quote(mapPath) + " " + kOrigin), "not both");
}

TEST_CASE("spf import: every option reaches the rawlog and the TUM files", "[io]")
{
	// Frames 100..109; odometry heading = track heading + 30 deg; a depth image for frame 104.
	auto d = freshDataset("cli_options");
	fs::create_directories(d.dir + "/depth");
	REQUIRE(cv::imwrite(d.dir + "/depth/depth_00104.png", cv::Mat(480, 848, CV_16UC1, cv::Scalar(1200))));
	// The camera config of cfg/ with one intrinsic changed: it must be the one in the rawlog.
	std::string yaml = slurp(std::string(SPF_SOURCE_DIR) + "/cfg/camera/d435i.yaml");
	const auto fxAt = yaml.find("fx: 419.92");
	REQUIRE(fxAt != std::string::npos);
	yaml.replace(fxAt, 10, "fx: 400.5");
	const std::string camYaml = d.dir + "/camera.yaml";
	std::ofstream(camYaml) << yaml;

	const std::string gt = d.dir + "/gt.tum", ngps = d.dir + "/ngps.tum", rawlog = d.dir + "/out.rawlog";
	// gm with every random part switched off by its own option: the fixes are the RTK track.
	const auto r = importCli(
		d, kOrigin + " --frames 102:109 --every 2 --rate 10 --odom-yaw-offset 180 --lidar-pose 0.1,0.2,0.3,90,0,0" +
			   " --gps-noise gm --gps-white-sigma 0 --gps-bias-sigma 0 --gps-outlier-rate 0 --gps-stated-sigma 2.5" +
			   " --camera " + quote(camYaml) + " --seed 5 --gt " + quote(gt) + " --noisy-gps-tum " + quote(ngps));
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("frames: 4 written of 10 rows (4 selected)") != std::string::npos);
	CHECK(r.out.find("gm:white=0,bias=0,tau=30,outlier_rate=0,outlier_dof=3,outlier_scale=4,stated=2.5") !=
		  std::string::npos);
	CHECK(r.out.find("index / 10.000000 Hz") != std::string::npos);
	CHECK(r.out.find("CAMERA 1") != std::string::npos);

	// --frames 102:109 --every 2: frames 102, 104, 106, 108 at t = 1e9 + index / 10.
	const long long kept[] = {102, 104, 106, 108};
	const auto truth = spf::readTum(gt), noisy = spf::readTum(ngps);
	REQUIRE(truth.size() == 4);
	REQUIRE(noisy.size() == 4);
	for (std::size_t k = 0; k < 4; ++k)
	{
		INFO("frame " << kept[k]);
		const auto& f = d.frames[std::size_t(kept[k] - 100)];
		CHECK(truth[k].t == Approx(1.0e9 + double(kept[k]) / 10.0).margin(1e-6));
		CHECK(noisy[k].t == truth[k].t);
		CHECK(truth[k].x == Approx(f.x).margin(1e-4));
		CHECK(truth[k].y == Approx(f.y).margin(1e-4));
		CHECK(noisy[k].x == Approx(truth[k].x).margin(1e-6));
		CHECK(noisy[k].y == Approx(truth[k].y).margin(1e-6));
	}

	std::map<std::string, std::vector<mrpt::obs::CObservation::Ptr>> obs;
	for (auto& o : readRawlogObservations(rawlog)) obs[o->sensorLabel].push_back(o);
	REQUIRE(obs["LIDAR"].size() == 4);
	REQUIRE(obs["ODOMETRY"].size() == 4);
	REQUIRE(obs["GPS"].size() == 4);
	REQUIRE(obs["CAMERA"].size() == 1);
	// --lidar-pose: metres and degrees; beam 0 points at yaw 90 deg + angle_min in the robot frame.
	auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(obs["LIDAR"][0]);
	REQUIRE(scan);
	CHECK(scan->sensorPose.x() == Approx(0.1));
	CHECK(scan->sensorPose.y() == Approx(0.2));
	CHECK(scan->sensorPose.z() == Approx(0.3));
	CHECK(std::abs(std::remainder(scan->sensorPose.yaw() + scan->getScanAngle(0) - (M_PI / 2 + kAngleMin), 2 * M_PI)) <
		  1e-5);
	// --odom-yaw-offset 180: the heading turned by pi, the position untouched.
	for (std::size_t k = 0; k < 4; ++k)
	{
		const auto& f = d.frames[std::size_t(kept[k] - 100)];
		auto odo = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(obs["ODOMETRY"][k]);
		REQUIRE(odo);
		CHECK(odo->odometry.x() == Approx(f.odomX).margin(1e-8));
		CHECK(std::abs(std::remainder(odo->odometry.phi() - (f.odomYaw + M_PI), 2 * M_PI)) < 1e-9);
		// --gps-stated-sigma: the accuracy the fix carries.
		const auto fix = spf::readGpsFix(*std::dynamic_pointer_cast<mrpt::obs::CObservationGPS>(obs["GPS"][k]), 10.0);
		REQUIRE(fix);
		CHECK(fix->sigma_m == Approx(2.5));
	}
	// --camera: the intrinsics of the given YAML.
	auto cam = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(obs["CAMERA"][0]);
	REQUIRE(cam);
	CHECK(cam->cameraParams.fx() == 400.5);
	CHECK(cam->cameraParams.fy() == 419.92);
	CHECK(mrpt::Clock::toDouble(cam->timestamp) == Approx(1.0e9 + 10.4).margin(1e-6));

	// Each gm parameter has its own option.
	const auto r2 = importCli(
		d, kOrigin + " --gps-noise gm --gps-white-sigma 0.5 --gps-bias-sigma 0.7 --gps-bias-tau 12" +
			   " --gps-outlier-rate 0.01 --gps-outlier-dof 5 --gps-outlier-scale 2");
	INFO(r2.out << r2.err);
	REQUIRE(r2.exitCode == 0);
	CHECK(r2.out.find("gps noise: gm:white=0.5,bias=0.7,tau=12,outlier_rate=0.01,outlier_dof=5,outlier_scale=2, "
					  "stated sigma 0.860 m") != std::string::npos);
	requireError(importCli(d, "--gps-noise gm --gps-bias-tau 0"), "bias tau must be > 0");
	requireError(importCli(d, "--gps-noise gm --gps-outlier-rate 1.5"), "outlier rate must be in [0, 1]");
}

TEST_CASE("spf bench import: times a whole import against a target", "[io]")
{
	auto d = freshDataset("bench_import");
	const auto r = runCli("bench import " + quote(d.dir) + " --repeats 2");
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("run 2: 10 frames") != std::string::npos);
	CHECK(std::regex_search(r.out, std::regex(R"(10 frames \(10830 LiDAR beams\), best of 2: [0-9.]+ s wall)")));
	CHECK(r.out.find("target: whole import < 10 s: met") != std::string::npos);
	// A target no import can meet fails the benchmark.
	requireError(runCli("bench import " + quote(d.dir) + " --repeats 1 --max-seconds 1e-9"), "exceeds the target");
	requireError(runCli("bench import " + quote(d.dir + "/nope")), "not a dataset folder");
}

TEST_CASE("dataset values: odometry 1e300, hex numbers and huge indices are refused", "[io]")
{
	SECTION("odometry at 1e300")
	{
		auto d = freshDataset("odom_huge");
		d.setCsvField(5, 6, "1e300");  // odom_pos_x
		requireError(importCli(d, kOrigin), "data.csv:5: odometry position beyond 1000 km");
	}
	SECTION("hexadecimal number")
	{
		auto d = freshDataset("hex");
		d.setCsvField(5, 6, "0x10");
		requireError(importCli(d, kOrigin), "data.csv:5: column 'odom_pos_x': not a decimal number: '0x10'");
	}
	SECTION("index of 10^20")
	{
		auto d = freshDataset("index_huge");
		d.setCsvField(5, 0, "100000000000000000000");
		requireError(importCli(d, kOrigin), "data.csv:5: index must be an integer in [0, 10^12]");
	}
}

TEST_CASE("dataset values: a data.csv with a UTF-8 byte-order mark imports", "[io]")
{
	auto d = freshDataset("bom");
	d.replaceCsvLine(1, "\xEF\xBB\xBF" + d.csvLine(1));
	const auto r = importCli(d, kOrigin);
	INFO(r.err);
	CHECK(r.exitCode == 0);
}

TEST_CASE("dataset values: a LiDAR header asking for 10^11 beams is an error, not std::bad_alloc", "[io]")
{
	auto d = freshDataset("lidar_increment");
	const std::string lidar = d.dir + "/lidar/lidar_00102.csv";
	std::string text = slurp(lidar);
	text = std::regex_replace(text, std::regex("angle_increment_rad,[^\n]*"), "angle_increment_rad,1e-12");
	std::ofstream(lidar) << text;
	const auto r = importCli(d, kOrigin);
	requireError(r, "lidar_00102.csv: angle_min_rad..angle_max_rad in steps of angle_increment_rad");
	CHECK(r.err.find("bad_alloc") == std::string::npos);
}

TEST_CASE("command-line values: NaN, inf and absurd numbers are refused before any work", "[io]")
{
	auto d = freshDataset("cli_values");
	requireError(importCli(d, kOrigin + " --odom-yaw-offset nan"), "--odom-yaw-offset");
	requireError(importCli(d, kOrigin + " --rate 1e-300"), "--rate");
	requireError(importCli(d, kOrigin + " --rate inf"), "--rate");
	requireError(importCli(d, kOrigin + " --heading-window nan"), "not a finite number");
	requireError(importCli(d, kOrigin + " --gps-noise iid:1e300"), "CEP must be >= 0 and <= 1000 m");
	requireError(importCli(d, kOrigin + " --gps-noise gm --gps-bias-sigma 1e300"), "bias sigma must be >= 0 and <= 1000 m");
	CHECK_FALSE(std::filesystem::exists(d.dir + "/out.rawlog"));
}
