#pragma once
// Simulated forward-looking RGB-D camera with an instance-segmentation front-end: a 16-bit
// depth image (mm) of the cylinders (and optionally the ground) and instance masks labelled
// trunk or pole, corrupted like a real detector (missed instances, false positives, class
// confusions, eroded or dilated masks).
//
// Frames: the camera's sensor frame follows MRPT's convention for CObservation3DRangeScan:
// +x forward (depth), +y left, +z up; pixel (u = column, v = row) sees the direction
// (1, (cx - u) / fx, (cy - v) / fy). The mount is level (yaw only): every image column is
// then one vertical plane and rendering the vertical cylinders is exact per column.

#include <mrpt/obs/CObservation3DRangeScan.h>

#include <opencv2/core.hpp>

#include <random>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/io/CameraConfig.h"
#include "libspf/io/DatasetObservations.h"
#include "libspf/sim/CylinderCaster.h"
#include "libspf/sim/Trajectory.h"
#include "libspf/sim/World.h"

namespace spf::sim
{
struct CameraParams
{
	bool enabled = true;
	int every = 1;	//!< render every N-th frame
	int width = 848, height = 480;
	double fx = 419.92, fy = 419.92, cx = 426.27, cy = 241.27;	//!< D435i depth intrinsics
	double x = 0.35, y = 0.0, z = 0.7, yawDeg = 0;  //!< mount on the robot base (level)
	double minDepth = 0.2, maxDepth = 10.0;	 //!< outside: depth 0 (invalid), like the D435
	double depthNoiseAt1m = 0.001;	//!< depth std [m] at 1 m, growing with depth^2
	bool ground = true;	 //!< render the ground plane z = 0
	// Detector errors (defaults loosely after the paper's segmentation APs, trunk 0.69 / pole 0.57)
	double missTrunk = 0.25, missPole = 0.35;  //!< probability an instance is not detected
	double confusion = 0.05;  //!< probability a detection gets the other class
	double falsePositives = 0.3;	 //!< mean number of spurious detections per frame
	int maskMorphPx = 2;  //!< each mask eroded or dilated by up to this many pixels
	int minInstancePixels = 30;	 //!< smaller visible parts are never detected
	int maxInstances = 32;	//!< nearest detections kept (bits of the pixel-label field)
};

struct Detection
{
	LandmarkClass cls = LandmarkClass::Trunk;  //!< the detector's class
	LandmarkClass trueCls = LandmarkClass::Background;	//!< Background for false positives
	int landmark = -1;	//!< Site::landmarks index of the true instance, -1 for false positives
	cv::Rect box;  //!< bounding box of `mask` in the image
	cv::Mat mask;  //!< CV_8U, box-sized, non-zero where the instance is
	double minDepth = 0;  //!< minimum valid depth under the mask [m] (0 if none)
};

struct CameraFrame
{
	cv::Mat depth;	//!< CV_16U, millimetres, 0 = no valid depth
	cv::Mat cylinderIds;  //!< CV_32S, index+1 into World::cylinders of the visible cylinder, 0 = none
	std::vector<Detection> detections;	//!< nearest first, at most maxInstances
	int visibleInstances = 0;  //!< true landmark instances large enough to be detectable
};

class CameraSim
{
   public:
	CameraSim(const World& world, const CameraParams& params);

	/** The exact image (no detector errors; depth noise still applies if configured). */
	CameraFrame renderTruth(const TruthSample& pose, std::mt19937_64& rng) const;
	/** Rendering plus detector errors. */
	CameraFrame render(const TruthSample& pose, std::mt19937_64& rng) const;

	/** The detections as an instance mask (the dataset layout's and the importer's): instance
	 * id k + 1 for detection k, one id per pixel (where masks overlap the nearer detection
	 * wins), class "trunk" or "pole". */
	InstanceMask instanceMask(const CameraFrame& frame) const;
	/** The camera as the importer's camera config (intrinsics, mount, max depth). */
	const CameraConfig& cameraConfig() const { return m_config; }
	/** The rawlog observation, built by the importer's builder (identical layouts): depth as
	 * the range image, the instance mask as pixelLabels. */
	mrpt::obs::CObservation3DRangeScan::Ptr toObservation(const CameraFrame& frame, mrpt::Clock::time_point t) const;

	const CameraParams& params() const { return m_p; }

   private:
	std::vector<Detection> trueInstances(const CameraFrame& f) const;
	void applyDetectorErrors(CameraFrame& f, std::mt19937_64& rng) const;
	const World& m_world;
	CameraParams m_p;
	CameraConfig m_config;
	CylinderCaster m_caster;
};
}  // namespace spf::sim
