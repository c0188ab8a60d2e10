#include <catch2/catch.hpp>

#include <regex>

#include "SyntheticDataset.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/map/CSemanticWallMap.h"
#include "tests/support/TempPath.h"

using namespace spf::test;

namespace
{
const std::string kOrigin = "--origin 53.2681,-0.5244";

CliResult importCli(const SyntheticDataset& d, const std::string& extra = "")
{
	return runCli("import " + quote(d.dir) + " -o " + quote(d.dir + "/out.rawlog") + " " + extra);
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
	fs::remove(d.dir + "/lidar/lidar_00105.csv");
	writeLidarCsv(d.dir + "/lidar/lidar_00107.csv", 300);
	const auto r = importCli(d, "--skip-bad " + kOrigin + " --gt " + quote(d.dir + "/gt.tum"));
	INFO(r.out << r.err);
	REQUIRE(r.exitCode == 0);
	CHECK(r.out.find("frames: 6 written of 10 rows") != std::string::npos);
	CHECK(r.out.find("skipped: 4") != std::string::npos);
	CHECK(r.out.find("malformed line: 1 (data.csv lines 3)") != std::string::npos);
	CHECK(r.out.find("non-finite value: 1 (data.csv lines 4)") != std::string::npos);
	CHECK(r.out.find("missing LiDAR file: 1 (data.csv lines 7)") != std::string::npos);
	CHECK(r.out.find("bad LiDAR file: 1 (data.csv lines 9)") != std::string::npos);
	CHECK(r.out.find("lidar_00107.csv:308: truncated scan") != std::string::npos);
	std::ifstream gt(d.dir + "/gt.tum");
	std::size_t poses = 0;
	for (std::string l; std::getline(gt, l);) poses += l[0] != '#';
	CHECK(poses == 6);

	// Without --skip-bad the same folder fails at the first problem.
	requireError(importCli(d, kOrigin), "data.csv:3: expected 14 fields, found 2");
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
