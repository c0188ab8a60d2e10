#pragma once
// An RGB-D camera as the importer needs it: depth and colour intrinsics, the colour camera's
// pose relative to the depth camera, the camera's pose on the robot, depth units.
// Loaded from a YAML file (cfg/camera/d435i.yaml); the defaults are that file's values.

#include <mrpt/img/TCamera.h>
#include <mrpt/poses/CPose3D.h>

#include <string>

namespace spf
{
struct CameraIntrinsics
{
	int width = 0, height = 0;
	double fx = 0, fy = 0, cx = 0, cy = 0;
	double dist[5] = {0, 0, 0, 0, 0};  //!< k1 k2 p1 p2 k3
	mrpt::img::TCamera toMrpt() const;
};

struct CameraConfig
{
	std::string name = "d435i";
	/** RealSense D435i depth stream, 848x480 (published with the Riseholme data). */
	CameraIntrinsics depth{848, 480, 419.92, 419.92, 426.27, 241.27, {0, 0, 0, 0, 0}};
	/** Colour stream, 1280x720: nominal D435i values (not published with the dataset). */
	CameraIntrinsics color{1280, 720, 910.0, 910.0, 640.0, 360.0, {0, 0, 0, 0, 0}};
	/** Colour camera in the depth camera's frame (x, y, z [m], yaw, pitch, roll [deg]). */
	double colorFromDepth[6] = {0, 0, 0, 0, 0, 0};
	/** Depth camera on the robot (x, y, z [m], yaw, pitch, roll [deg]); MRPT convention:
	 * the camera looks along +X of this pose. */
	double sensorPose[6] = {0, 0, 0, 0, 0, 0};
	double depthUnits = 0.001;	//!< [m] per unit of the 16-bit depth PNG
	double maxDepth = 10.0;	 //!< [m]

	mrpt::poses::CPose3D sensorPose3D() const;
	/** MRPT's relativePoseIntensityWRTDepth: the colour camera's optical frame (z forward)
	 * relative to the depth sensor frame (x forward), including colorFromDepth. */
	mrpt::poses::CPose3D intensityWrtDepth() const;
};

class YamlSection;

/** Reads the pinhole keys width, height, fx, fy, cx, cy of a camera section into `c` (the
 * values it holds are the defaults); the keys are the same in a camera YAML and in a simulator
 * scenario's camera. The caller checks them. */
void readPinholeIntrinsics(YamlSection& y, CameraIntrinsics& c);

/** Reads a camera YAML (keys: name, depth/color {width, height, fx, fy, cx, cy, dist},
 * color_from_depth, sensor_pose [x,y,z,yaw,pitch,roll], depth_units_m, max_depth_m; absent
 * keys keep the defaults). Throws spf::Error naming the file and key on bad input. */
CameraConfig loadCameraConfig(const std::string& path);
}  // namespace spf
