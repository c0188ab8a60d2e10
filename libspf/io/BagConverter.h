#pragma once
// ROS 1 (.bag) and ROS 2 (folder with metadata.yaml, .db3, .mcap) recordings -> the
// dataset-folder layout, by the project's Python converter (tools/rosbag/spf_bag.py, which
// reads bags with rosbags in the project's virtual environment; see docs/import.md). The
// folder is then imported like any dataset folder, so a bag and the folder it was written
// from give the same rawlog.

#include <optional>
#include <string>
#include <vector>

#include "libspf/io/CameraConfig.h"

namespace spf
{
/** True for a ROS bag: a file ending in .bag, .db3 or .mcap, or a folder holding a ROS 2
 * metadata.yaml (and no data.csv). */
bool isRosBag(const std::string& path);

struct BagTopics
{
	std::string lidar, odom, rtk, gps, depth, color, mask, depthInfo, colorInfo;
};

struct BagConvertOptions
{
	std::string bag;
	std::string outDir;	 //!< the dataset folder to write (created)
	BagTopics topics;  //!< empty: chosen by type
	std::string baseFrame;	//!< empty: the odometry's child frame
	double maxAge = 1.0;  //!< oldest odometry / fix a scan takes [s]
	std::string python;	 //!< interpreter with rosbags (the project's .venv)
	std::string script;	 //!< tools/rosbag/spf_bag.py
};

/** What the converter found: the topics used, the mounts from TF, the frames written. */
struct BagConversion
{
	BagTopics topics;
	std::size_t frames = 0, scans = 0, cameraFrames = 0;
	std::vector<std::pair<std::string, std::size_t>> dropped;  //!< reason, count
	bool groundTruth = false;  //!< an RTK topic was found (latitude/longitude = RTK)
	bool recordedGps = false;  //!< gps_* columns hold the filter's recorded fixes
	std::string baseFrame, lidarFrame;
	std::optional<std::vector<double>> lidarPose;  //!< x,y,z,yaw,pitch,roll (m, deg) from TF
	std::optional<std::string> cameraYaml;	//!< camera config written from CameraInfo + TF
	std::string describe() const;  //!< summary lines
};

/** The interpreter and script: $SPF_PYTHON / $SPF_BAG_TOOL, else those under `sourceDir`. */
BagConvertOptions defaultBagTool(const std::string& sourceDir);

/** Runs the converter; throws spf::Error with its message (naming the bag) on failure. */
BagConversion convertBag(const BagConvertOptions& opts);
}  // namespace spf
