#pragma once
// The flat dataset folder layout of the real recordings (see the Riseholme README and
// docs/import.md): data.csv (one row per frame) + lidar/lidar_NNNNN.csv + depth/depth_NNNNN.png
// (16-bit mm) + masks/mask_NNNNN.png (16-bit instance ids) with its masks/mask_NNNNN.csv
// sidecar (instance,class), so that `spf import` is exercised end to end. The GPS columns hold
// the true (RTK-grade) antenna position, as in the real data; a `timestamp` column and an
// `altitude` column carry the simulated time and the antenna height. noisy_gps.csv beside
// data.csv holds the fixes the simulator gave the filter (a second receiver, e.g. for a bag
// of the recording). Every number is written so that it reads back as the same double (and
// the odometry heading through its quaternion), so an import reproduces the simulator's
// observations bit for bit.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/CameraConfig.h"
#include "libspf/io/LidarCsv.h"
#include "libspf/io/DatasetObservations.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
class AtomicFile;
}

namespace spf::sim
{
class DatasetWriter
{
   public:
	/** Creates `dir` with its sub-folders and the data.csv header, and writes camera.yaml
	 * (the importer's camera config of the simulated camera) and IMPORT.txt (the `spf import`
	 * command that reproduces the simulator's rawlog layout, sensor mounts included). */
	DatasetWriter(
		const std::string& dir, const CameraConfig& camera, const mrpt::poses::CPose3D& lidarPose,
		const GeoOrigin& frame);
	~DatasetWriter();

	struct Frame
	{
		int index = 0;
		mrpt::Clock::time_point stamp{};  //!< the rawlog's timestamp
		GeodeticPoint rtk;	//!< true antenna position
		double odomX = 0, odomY = 0, odomYaw = 0;
		const LidarScanCsv* scan = nullptr;
		const cv::Mat* depth = nullptr;	 //!< CV_16U mm, or null (no image this frame)
		const InstanceMask* mask = nullptr;	//!< instance ids + classes, or null
		const GpsFix* gps = nullptr;  //!< the fix given to the filter, or null (none this frame)
	};
	void write(const Frame& f);
	/** Writes data.csv, which names every frame's files, and noisy_gps.csv: a folder without
	 * data.csv is an export that did not finish (the per-frame files are written in place as
	 * they come). */
	void finish();

   private:
	std::string m_dir;
	std::unique_ptr<AtomicFile> m_csv, m_gps;
};
}  // namespace spf::sim
