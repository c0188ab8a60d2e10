#pragma once
// The flat dataset folder layout of the real recordings (see the Riseholme README and
// docs/import.md): data.csv (one row per frame) + lidar/lidar_NNNNN.csv + depth/depth_NNNNN.png
// (16-bit mm) + mask/mask_NNNNN.png (16-bit instance labels: 1000 * class + instance), so that
// `spf import` is exercised end to end. The GPS columns hold the true (RTK-grade) antenna
// position, as in the real data; a `timestamp` column carries the simulated time.

#include <fstream>
#include <string>

#include <opencv2/core.hpp>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/sim/LidarSim.h"

namespace spf::sim
{
class DatasetWriter
{
   public:
	/** Creates `dir` with its sub-folders and the data.csv header. */
	DatasetWriter(const std::string& dir, const LidarSim& lidar);

	struct Frame
	{
		int index = 0;
		double timestamp = 0;  //!< seconds (the rawlog's timestamp as a double)
		GeodeticPoint rtk;	//!< true antenna position
		double odomX = 0, odomY = 0, odomYaw = 0;
		const LidarScan* scan = nullptr;
		const cv::Mat* depth = nullptr;	 //!< CV_16U mm, or null (no image this frame)
		const cv::Mat* mask = nullptr;	//!< CV_16U instance labels, or null
	};
	void write(const Frame& f);

   private:
	std::string m_dir;
	const LidarSim& m_lidar;
	std::ofstream m_csv;
};
}  // namespace spf::sim
