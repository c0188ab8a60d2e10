#include "libspf/sim/DatasetExport.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "libspf/core/Error.h"

namespace spf::sim
{
namespace fs = std::filesystem;

DatasetWriter::DatasetWriter(const std::string& dir, const LidarSim& lidar) : m_dir(dir), m_lidar(lidar)
{
	std::error_code ec;
	for (const char* sub : {"lidar", "depth", "mask"}) fs::create_directories(fs::path(dir) / sub, ec);
	if (ec) throw Error(dir + ": cannot create the dataset folder: " + ec.message());
	m_csv.open(fs::path(dir) / "data.csv");
	if (!m_csv) throw Error(dir + "/data.csv: cannot write");
	m_csv << "index,timestamp,rgb_image,depth_image,mask_image,lidar_csv,latitude,longitude,odom_pos_x,odom_pos_y,"
			 "odom_pos_z,odom_orient_x,odom_orient_y,odom_orient_z,odom_orient_w,master_topic\n";
}

void DatasetWriter::write(const Frame& f)
{
	char name[64];
	std::snprintf(name, sizeof(name), "%05d", f.index);
	const std::string lidarRel = std::string("lidar/lidar_") + name + ".csv";
	const std::string depthRel = f.depth ? std::string("depth/depth_") + name + ".png" : "";
	const std::string maskRel = f.mask ? std::string("mask/mask_") + name + ".png" : "";
	{
		FILE* out = std::fopen((fs::path(m_dir) / lidarRel).c_str(), "w");
		if (!out) throw Error(m_dir + "/" + lidarRel + ": cannot write");
		const auto& a = m_lidar.beamAngles();
		const auto& p = m_lidar.params();
		std::fprintf(out, "# angle_min_rad,%.9f\n# angle_max_rad,%.9f\n# angle_increment_rad,%.9f\n", a.front(), a.back(), m_lidar.increment());
		std::fprintf(out, "# time_increment_s,0.000000000\n# scan_time_s,0.033333333\n");
		std::fprintf(out, "# range_min_m,%.9f\n# range_max_m,%.9f\n", p.minRange, p.maxRange);
		std::fprintf(out, "beam_index,angle_rad,range_m,intensity\n");
		for (std::size_t i = 0; i < a.size(); ++i)
		{
			// No return is written beyond range_max, like the real recordings (51.0 for 50 m).
			const double r = f.scan->valid[i] ? f.scan->ranges[i] : p.maxRange + 1.0;
			std::fprintf(out, "%zu,%.9f,%.9f,\n", i, a[i], r);
		}
		if (std::fclose(out) != 0) throw Error(m_dir + "/" + lidarRel + ": write failed");
	}
	const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, 1};
	if (f.depth && !cv::imwrite((fs::path(m_dir) / depthRel).string(), *f.depth, png))
		throw Error(m_dir + "/" + depthRel + ": cannot write");
	if (f.mask && !cv::imwrite((fs::path(m_dir) / maskRel).string(), *f.mask, png))
		throw Error(m_dir + "/" + maskRel + ": cannot write");
	char line[512];
	std::snprintf(
		line, sizeof(line), "%d,%.6f,,%s,%s,%s,%.12f,%.12f,%.9f,%.9f,0,0,0,%.12f,%.12f,/gps/filtered\n", f.index,
		f.timestamp, depthRel.c_str(), maskRel.c_str(), lidarRel.c_str(), f.rtk.lat_deg, f.rtk.lon_deg, f.odomX,
		f.odomY, std::sin(0.5 * f.odomYaw), std::cos(0.5 * f.odomYaw));
	m_csv << line;
	if (!m_csv) throw Error(m_dir + "/data.csv: write failed");
}
}  // namespace spf::sim
