#include "libspf/sim/DatasetExport.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/io/CsvText.h"
#include "libspf/io/DatasetReader.h"
#include <sstream>

namespace spf::sim
{
namespace fs = std::filesystem;

DatasetWriter::DatasetWriter(
	const std::string& dir, const CameraConfig& cam, const mrpt::poses::CPose3D& lidarPose, const GeoOrigin& frame)
	: m_dir(dir)
{
	std::error_code ec;
	for (const char* sub : {"lidar", "depth", "masks"}) fs::create_directories(fs::path(dir) / sub, ec);
	if (ec) throw Error(dir + ": cannot create the dataset folder: " + ec.message());
	m_csv = std::make_unique<AtomicFile>((fs::path(dir) / "data.csv").string());
	m_csv->stream() << "index,timestamp,rgb_image,depth_image,mask_image,lidar_csv,latitude,longitude,altitude,odom_pos_x,odom_pos_y,"
			 "odom_pos_z,odom_orient_x,odom_orient_y,odom_orient_z,odom_orient_w,master_topic\n";
	m_gps = std::make_unique<AtomicFile>((fs::path(dir) / "noisy_gps.csv").string());
	m_gps->stream() << "timestamp,latitude,longitude,altitude,sigma_m,fix_quality\n";
	{
		std::ostringstream y;
		char buf[1024];
		auto intr = [&](const char* key, const CameraIntrinsics& c) {
			std::snprintf(
				buf, sizeof(buf), "%s:\n  width: %d\n  height: %d\n  fx: %s\n  fy: %s\n  cx: %s\n  cy: %s\n  dist: [%s, %s, %s, %s, %s]\n",
				key, c.width, c.height, csv::exact(c.fx).c_str(), csv::exact(c.fy).c_str(), csv::exact(c.cx).c_str(),
				csv::exact(c.cy).c_str(), csv::exact(c.dist[0]).c_str(), csv::exact(c.dist[1]).c_str(),
				csv::exact(c.dist[2]).c_str(), csv::exact(c.dist[3]).c_str(), csv::exact(c.dist[4]).c_str());
			y << buf;
		};
		y << "# The simulated RGB-D camera (spf simulate), for spf import --camera.\nname: " << cam.name << "\n";
		intr("depth", cam.depth);
		intr("color", cam.color);
		auto list = [](const double* v) {
			std::string out;
			for (int i = 0; i < 6; ++i) out += (i ? ", " : "") + csv::exact(v[i]);
			return "[" + out + "]";
		};
		y << "color_from_depth: " << list(cam.colorFromDepth) << "\nsensor_pose: " << list(cam.sensorPose)
		  << "\ndepth_units_m: " << csv::exact(cam.depthUnits) << "\nmax_depth_m: " << csv::exact(cam.maxDepth) << "\n";
		writeFileAtomically((fs::path(dir) / "camera.yaml").string(), y.str());
	}
	{
		char buf[1024];
		std::snprintf(
			buf, sizeof(buf),
			"# Run in the simulation's output folder: imports this dataset with the simulator's sensor\n"
			"# mounts and the ground truth in the frame of ground_truth.tum (the GPS columns hold the\n"
			"# true antenna positions; degrade them with --gps-noise as for real data).\n"
			"spf import %s -o imported.rawlog --camera %s/camera.yaml --lidar-pose %.6f,%.6f,%.6f,%.6f,%.6f,%.6f "
			"--origin %.10f,%.10f,%.4f --gt imported_gt.tum\n",
			fs::path(dir).filename().c_str(), fs::path(dir).filename().c_str(), lidarPose.x(), lidarPose.y(), lidarPose.z(), lidarPose.yaw() * 180 / M_PI,
			lidarPose.pitch() * 180 / M_PI, lidarPose.roll() * 180 / M_PI, frame.latDeg(), frame.lonDeg(), frame.heightM());
		writeFileAtomically((fs::path(dir) / "IMPORT.txt").string(), buf);
	}
}

DatasetWriter::~DatasetWriter() = default;

void DatasetWriter::finish()
{
	m_gps->commit();
	m_csv->commit();
}

void DatasetWriter::write(const Frame& f)
{
	char name[64];
	std::snprintf(name, sizeof(name), "%05d", f.index);
	const std::string lidarRel = std::string("lidar/lidar_") + name + ".csv";
	const std::string depthRel = f.depth ? std::string("depth/depth_") + name + ".png" : "";
	const std::string maskRel = f.mask ? std::string("masks/mask_") + name + ".png" : "";
	{
		FILE* out = std::fopen((fs::path(m_dir) / lidarRel).c_str(), "w");
		if (!out) throw Error(m_dir + "/" + lidarRel + ": cannot write");
		const LidarScanCsv& sc = *f.scan;
		const std::pair<const char*, double> header[] = {
			{"angle_min_rad", sc.angleMin},		  {"angle_max_rad", sc.angleMax}, {"angle_increment_rad", sc.angleIncrement},
			{"time_increment_s", sc.timeIncrement}, {"scan_time_s", sc.scanTime}, {"range_min_m", sc.rangeMin},
			{"range_max_m", sc.rangeMax}};
		for (const auto& [key, v] : header) std::fprintf(out, "# %s,%s\n", key, csv::exact(v).c_str());
		std::fprintf(out, "beam_index,angle_rad,range_m,intensity\n");
		// Ranges are single precision: 9 significant digits read back as the same float.
		for (std::size_t i = 0; i < sc.ranges.size(); ++i) std::fprintf(out, "%zu,%.9f,%.9g,\n", i, sc.angle(i), sc.ranges[i]);
		if (std::fclose(out) != 0) throw Error(m_dir + "/" + lidarRel + ": write failed");
	}
	const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, 1};
	if (f.depth && !cv::imwrite((fs::path(m_dir) / depthRel).string(), *f.depth, png))
		throw Error(m_dir + "/" + depthRel + ": cannot write");
	if (f.mask)
	{
		if (!cv::imwrite((fs::path(m_dir) / maskRel).string(), f.mask->ids, png))
			throw Error(m_dir + "/" + maskRel + ": cannot write");
		const fs::path sidecar = (fs::path(m_dir) / maskRel).replace_extension(".csv");
		std::ofstream cls(sidecar);
		cls << "instance,class\n";
		for (const auto& [id, name] : f.mask->classOf) cls << id << "," << name << "\n";
		if (!cls) throw Error(sidecar.string() + ": cannot write");
	}
	const std::string time = csv::exactTime(f.stamp);
	const auto q = yawQuaternion(f.odomYaw);  // reads back as exactly odomYaw
	m_csv->stream() << f.index << "," << time << ",," << depthRel << "," << maskRel << "," << lidarRel << ","
					<< csv::exact(f.rtk.lat_deg) << "," << csv::exact(f.rtk.lon_deg) << "," << csv::exact(f.rtk.height_m)
					<< "," << csv::exact(f.odomX) << "," << csv::exact(f.odomY) << ",0,0,0," << csv::exact(q[0]) << ","
					<< csv::exact(q[1]) << ",/gps/filtered\n";
	if (f.gps)
		m_gps->stream() << time << "," << csv::exact(f.gps->position.lat_deg) << ","
						<< csv::exact(f.gps->position.lon_deg) << "," << csv::exact(f.gps->position.height_m) << ","
						<< csv::exact(f.gps->sigma_m) << "," << f.gps->fixQuality << "\n";
}
}  // namespace spf::sim
