#include "libspf/sim/DatasetExport.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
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
	{
		std::ostringstream y;
		char buf[1024];
		auto intr = [&](const char* key, const CameraIntrinsics& c) {
			std::snprintf(
				buf, sizeof(buf), "%s:\n  width: %d\n  height: %d\n  fx: %.6f\n  fy: %.6f\n  cx: %.6f\n  cy: %.6f\n  dist: [0, 0, 0, 0, 0]\n",
				key, c.width, c.height, c.fx, c.fy, c.cx, c.cy);
			y << buf;
		};
		y << "# The simulated RGB-D camera (spf simulate), for spf import --camera.\nname: " << cam.name << "\n";
		intr("depth", cam.depth);
		intr("color", cam.color);
		const double* c = cam.colorFromDepth;
		const double* s = cam.sensorPose;
		std::snprintf(
			buf, sizeof(buf),
			"color_from_depth: [%g, %g, %g, %g, %g, %g]\nsensor_pose: [%.6f, %.6f, %.6f, %.6f, %.6f, %.6f]\n"
			"depth_units_m: %g\nmax_depth_m: %g\n",
			c[0], c[1], c[2], c[3], c[4], c[5], s[0], s[1], s[2], s[3], s[4], s[5], cam.depthUnits, cam.maxDepth);
		y << buf;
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

void DatasetWriter::finish() { m_csv->commit(); }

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
		std::fprintf(out, "# angle_min_rad,%.9f\n# angle_max_rad,%.9f\n# angle_increment_rad,%.9f\n", sc.angleMin, sc.angleMax, sc.angleIncrement);
		std::fprintf(out, "# time_increment_s,%.9f\n# scan_time_s,%.9f\n", sc.timeIncrement, sc.scanTime);
		std::fprintf(out, "# range_min_m,%.9f\n# range_max_m,%.9f\n", sc.rangeMin, sc.rangeMax);
		std::fprintf(out, "beam_index,angle_rad,range_m,intensity\n");
		for (std::size_t i = 0; i < sc.ranges.size(); ++i) std::fprintf(out, "%zu,%.9f,%.9f,\n", i, sc.angle(i), sc.ranges[i]);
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
	char line[512];
	std::snprintf(
		line, sizeof(line), "%d,%.7f,,%s,%s,%s,%.12f,%.12f,%.4f,%.9f,%.9f,0,0,0,%.12f,%.12f,/gps/filtered\n", f.index,
		f.timestamp, depthRel.c_str(), maskRel.c_str(), lidarRel.c_str(), f.rtk.lat_deg, f.rtk.lon_deg, f.rtk.height_m, f.odomX,
		f.odomY, std::sin(0.5 * f.odomYaw), std::cos(0.5 * f.odomYaw));
	m_csv->stream() << line;
}
}  // namespace spf::sim
