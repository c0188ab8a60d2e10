#pragma once
// Camera path of the front-end (paper III-B): for every instance mask, the landmark's range is
// a low statistic (minimum by default) of the valid depths under the mask, its bearing comes
// from the pinhole model of the camera that produced the mask, and the 3D point is taken to
// the robot frame by the camera's extrinsic -> a BEV landmark.
//
// Conventions (MRPT's CObservation3DRangeScan): the depth camera frame looks along +X
// (+Y left, +Z up); pixel (column c, row r) at depth d is the point
//     x = d,  y = (cx - c) d / fx,  z = (cy - r) d / fy      (cameraParams, rangeImage)
// The colour camera sits at relativePoseIntensityWRTDepth in the depth camera's frame; that
// pose includes the axis change to the optical convention (+Z forward, +X right, +Y down),
// so a colour pixel (u, v) at depth z is the optical point ((u-cx) z/fx, (v-cy) z/fy, z) in
// that frame (cameraParamsIntensity). sensorPose places the depth camera on the robot.
// Masks in colour pixels use a depth image registered into the colour camera (each depth
// pixel re-projected; nearest surface wins), and always the colour intrinsics.

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/img/TCamera.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/poses/CPose3D.h>
#include <opencv2/core.hpp>

#include <vector>

#include "libspf/frontend/FrontendTypes.h"
#include "libspf/frontend/InstanceMask.h"

namespace spf::frontend
{
/** Pixel whose column/row gives the landmark's bearing. */
enum class BearingPixel
{
	MaskCentroid,  //!< centroid of the mask (robust to ragged mask edges)
	DepthPixel	//!< the pixel whose depth was selected by the statistic
};

struct TCameraProjectorOptions : public mrpt::config::CLoadableOptions
{
	/** Range statistic: 0 = minimum valid depth (the paper); p in (0,100) = p-th percentile of
	 * the valid depths under the mask (the minimum is fragile: one stray pixel decides it). */
	double depthPercentile = 0;
	double minDepth = 0.2;	//!< [m] depths outside [minDepth, maxDepth] are not valid
	double maxDepth = 10.0;	 //!< [m] (the reference code drops detections beyond 10 m)
	int minValidPixels = 5;	 //!< masks with fewer valid depth pixels are dropped
	double minScore = 0;  //!< masks with a lower detector score are dropped
	BearingPixel bearingPixel = BearingPixel::MaskCentroid;
	/** [m] moves the BEV point this much further along the viewing ray: the depth measures the
	 * landmark's front surface, the map holds its centre (e.g. a trunk radius, 0.04). */
	double surfaceToCentre = 0;

	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void dumpToTextStream(std::ostream& out) const override;
	void validate() const;
};

/** The geometry of one RGB-D frame, independent of MRPT's observation class. */
struct CameraFrame
{
	cv::Mat1f depth;  //!< depth camera image: depth along its +X axis [m], 0 = invalid
	mrpt::img::TCamera depthCamera, colourCamera;
	mrpt::poses::CPose3D colourWrtDepth{0, 0, 0, -M_PI / 2, 0, -M_PI / 2};	//!< MRPT's default: coincident
	mrpt::poses::CPose3D depthOnRobot;	//!< the depth camera on the robot
};

/** From an MRPT observation: rangeImage x rangeUnits (ranges converted to depths when
 * range_is_depth is false), both intrinsics, the colour pose and sensorPose. Throws spf::Error
 * if it has no range image or its size disagrees with cameraParams. */
CameraFrame cameraFrameFrom(const mrpt::obs::CObservation3DRangeScan& obs);

/** Depth along the colour camera's optical axis at every colour pixel (0 = no depth). */
cv::Mat1f registerDepthToColour(const CameraFrame& frame);

struct CameraProjectionStats
{
	int masks = 0, lowScore = 0, tooFewDepthPixels = 0, projected = 0;
};

class CameraLandmarkProjector
{
   public:
	explicit CameraLandmarkProjector(TCameraProjectorOptions opts = {});
	const TCameraProjectorOptions& options() const { return m_opts; }

	/** BEV landmarks in the robot frame, one per usable mask. Throws spf::Error if a mask's
	 * size differs from the image of its space. */
	std::vector<BevLandmark> project(const CameraFrame& frame, const InstanceMaskSet& masks,
		CameraProjectionStats* stats = nullptr) const;

   private:
	TCameraProjectorOptions m_opts;
};

}  // namespace spf::frontend
