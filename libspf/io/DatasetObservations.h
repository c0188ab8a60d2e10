#pragma once
// MRPT observations built from dataset-folder inputs (one function per sensor), so that the
// importer and the simulator produce identical observation layouts.

#include <mrpt/core/Clock.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPose3D.h>

#include <opencv2/core/mat.hpp>

#include <map>
#include <string>

#include "libspf/io/CameraConfig.h"
#include "libspf/io/LidarCsv.h"

namespace spf
{
/** A 2D scan, label "LIDAR". MRPT spaces N beams evenly over `aperture` centred on the
 * sensor's x axis; the CSV's beams start at angle_min instead, so aperture = (N-1) * increment
 * and the sensor pose is the extrinsic rotated by the scan's centre angle
 * (angle_min + aperture/2): beam i then points at exactly angle_min + i * increment in the
 * extrinsic's frame. Beams outside [range_min, range_max] (the no-return value 51.0) are
 * and non-finite ones (stored as 0) are marked invalid. */
mrpt::obs::CObservation2DRangeScan::Ptr makeScanObservation(
	const LidarScanCsv& scan, const mrpt::poses::CPose3D& extrinsic, mrpt::Clock::time_point t,
	float stdError = 0.03f);

/** Odometry, label "ODOMETRY": absolute planar pose (x, y, yaw). */
mrpt::obs::CObservationOdometry::Ptr makeOdometryObservation(
	double x, double y, double yaw, mrpt::Clock::time_point t);

/** Instance mask of one depth frame: pixel value = instance id (0 = none), and each
 * instance's class name. */
struct InstanceMask
{
	cv::Mat ids;  //!< CV_16U, same size as the depth image
	std::map<int, std::string> classOf;	 //!< instance id -> class ("instance" if unknown)
};

/** Largest number of instances one frame's mask may hold (one bit each in pixelLabels). */
constexpr int kMaxMaskInstances = 64;

/** An RGB-D frame, label "CAMERA": depth (CV_16U, in camera.depthUnits) as range_is_depth
 * range image, optional colour (CV_8UC3 BGR; empty = none), both intrinsics, and the mask
 * as pixelLabels (TPixelLabelInfo<1|2|4|8>, the narrowest that fits; label i = instance of the
 * i-th smallest id, named "<class>/<id>").
 * Throws spf::Error if sizes disagree with the camera config or the mask. */
mrpt::obs::CObservation3DRangeScan::Ptr makeRgbdObservation(
	const cv::Mat& depth, const cv::Mat& color, const InstanceMask* mask, const CameraConfig& camera,
	mrpt::Clock::time_point t);
}  // namespace spf
