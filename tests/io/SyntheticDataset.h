#pragma once
// Small dataset folders written by the tests (never copied from real data): a data.csv and
// LiDAR CSVs on a known path, with optional timestamp column and images.

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"
#include "tests/support/TempPath.h"

namespace spf::test
{
namespace fs = std::filesystem;

inline const GeoOrigin& testOrigin()
{
	static const GeoOrigin o(53.2681, -0.5244, 0.0);
	return o;
}

/** Beam i of the synthetic scan: 51.0 (no return) every 10th beam, NaN at beam 7, else a ramp. */
inline double syntheticRange(std::size_t i)
{
	if (i == 7) return std::nan("");
	if (i % 10 == 0) return 51.0;
	return 1.0 + 0.01 * double(i % 400);
}

constexpr double kAngleMin = 0.001592549, kAngleInc = 0.0058, kAngleMax = 6.281592758;
constexpr std::size_t kBeams = 1083;

inline void writeLidarCsv(const std::string& path, std::size_t beams = kBeams)
{
	std::ofstream f(path);
	f << "# angle_min_rad," << kAngleMin << "\n# angle_max_rad," << kAngleMax << "\n# angle_increment_rad,"
	  << kAngleInc << "\n# time_increment_s,0.000000000\n# scan_time_s,0.033333302\n"
	  << "# range_min_m,0.300000012\n# range_max_m,50.000000000\nbeam_index,angle_rad,range_m,intensity\n";
	char buf[128];
	for (std::size_t i = 0; i < beams; ++i)
	{
		const double r = syntheticRange(i);
		if (std::isnan(r))
			std::snprintf(buf, sizeof(buf), "%zu,%.9f,nan,\n", i, kAngleMin + double(i) * kAngleInc);
		else
			std::snprintf(buf, sizeof(buf), "%zu,%.9f,%.9f,\n", i, kAngleMin + double(i) * kAngleInc, r);
		f << buf;
	}
}

struct SynthFrame
{
	long long index;
	double x, y;  //!< true ENU position in testOrigin()
	double odomX, odomY, odomYaw;
	double timestamp = 0;  //!< written only with a timestamp column
};

struct SyntheticDataset
{
	std::string dir;
	std::vector<SynthFrame> frames;
	bool timestampColumn = false;
	bool sharedLidar = false;  //!< every row uses lidar/lidar_shared.csv (large, fast datasets)

	/** (Re)creates the folder with data.csv and the LiDAR files. */
	void write() const
	{
		fs::remove_all(dir);
		fs::create_directories(dir + "/lidar");
		std::ofstream csv(dir + "/data.csv");
		csv << "index,";
		if (timestampColumn) csv << "timestamp,";
		csv << "rgb_image,depth_image,lidar_csv,latitude,longitude,odom_pos_x,odom_pos_y,odom_pos_z,"
			   "odom_orient_x,odom_orient_y,odom_orient_z,odom_orient_w,master_topic\n";
		if (sharedLidar) writeLidarCsv(dir + "/lidar/lidar_shared.csv");
		char buf[512];
		for (const auto& f : frames)
		{
			const auto g = testOrigin().toGeodetic({f.x, f.y, 0.0});
			char lidar[64];
			if (sharedLidar)
				std::snprintf(lidar, sizeof(lidar), "lidar/lidar_shared.csv");
			else
			{
				std::snprintf(lidar, sizeof(lidar), "lidar/lidar_%05lld.csv", f.index);
				writeLidarCsv(dir + "/" + lidar);
			}
			csv << f.index << ",";
			if (timestampColumn)
			{
				std::snprintf(buf, sizeof(buf), "%.6f,", f.timestamp);
				csv << buf;
			}
			std::snprintf(
				buf, sizeof(buf), "rgb/rgb_%05lld.png,depth/depth_%05lld.png,%s,%.13f,%.13f,%.9f,%.9f,0,0,0,%.12f,%.12f,/gps/filtered\n",
				f.index, f.index, lidar, g.lat_deg, g.lon_deg, f.odomX, f.odomY, std::sin(0.5 * f.odomYaw),
				std::cos(0.5 * f.odomYaw));
			csv << buf;
		}
	}

	std::string csvPath() const { return dir + "/data.csv"; }

	/** Replaces line `lineNo` (1-based, header = 1) of data.csv. */
	void replaceCsvLine(std::size_t lineNo, const std::string& text) const
	{
		std::ifstream in(csvPath());
		std::vector<std::string> lines;
		for (std::string l; std::getline(in, l);) lines.push_back(l);
		in.close();
		lines.at(lineNo - 1) = text;
		std::ofstream out(csvPath());
		for (const auto& l : lines) out << l << "\n";
	}
	/** Sets field `col` (0-based) of line `lineNo` of data.csv. */
	void setCsvField(std::size_t lineNo, std::size_t col, const std::string& value) const
	{
		std::vector<std::string> f;
		std::stringstream ss(csvLine(lineNo));
		for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
		f.at(col) = value;
		std::string joined;
		for (std::size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
		replaceCsvLine(lineNo, joined);
	}
	std::string csvLine(std::size_t lineNo) const
	{
		std::ifstream in(csvPath());
		std::string l;
		for (std::size_t i = 0; i < lineNo; ++i) std::getline(in, l);
		return l;
	}
};

/** A straight drive east at 0.5 m/s (10 frames at 2 Hz-ish spacing of index), a stop, then
 * north: headings 0 then pi/2. Odometry: the same path in an odometry frame rotated by 30 deg. */
inline SyntheticDataset lShapedDataset(const std::string& name, std::size_t nEast = 12, std::size_t nStill = 20,
									   std::size_t nNorth = 12)
{
	SyntheticDataset d;
	d.dir = spf::test::scratchPath("synthetic/") + name;
	long long index = 100;
	const double step = 0.5 / 3.4;	// 0.5 m/s at 3.4 Hz
	const double rot = 30.0 * M_PI / 180.0;
	auto add = [&](double x, double y, double yaw) {
		const double ox = std::cos(rot) * x - std::sin(rot) * y, oy = std::sin(rot) * x + std::cos(rot) * y;
		d.frames.push_back({index, x, y, ox, oy, yaw + rot, 50.0 + double(index - 100) * 0.25});
		++index;
	};
	double x = 2.0, y = -3.0;
	for (std::size_t i = 0; i < nEast; ++i, x += step) add(x, y, 0.0);
	for (std::size_t i = 0; i < nStill; ++i) add(x, y, 0.0);
	for (std::size_t i = 0; i < nNorth; ++i)
	{
		y += step;
		add(x, y, M_PI / 2);
	}
	return d;
}

struct CliResult
{
	int exitCode;
	std::string out, err;
};

inline std::string slurp(const std::string& path)
{
	std::ifstream f(path, std::ios::binary);
	std::stringstream ss;
	ss << f.rdbuf();
	return ss.str();
}

/** Runs `spf <args>` and captures exit code, stdout, stderr. */
inline CliResult runCli(const std::string& args)
{
	static int counter = 0;
	// Unique per process too: CTest runs test cases in parallel processes.
	const std::string base = spf::test::scratchPath("synthetic/cli_") + std::to_string(::getpid()) + "_" +
							 std::to_string(++counter);
	fs::create_directories(spf::test::scratchPath("synthetic"));
	const std::string cmd = std::string("\"") + SPF_CLI + "\" " + args + " >" + base + ".out 2>" + base + ".err";
	const int rc = std::system(cmd.c_str());
	return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(base + ".out"), slurp(base + ".err")};
}

inline std::string quote(const std::string& s) { return "\"" + s + "\""; }
}  // namespace spf::test
