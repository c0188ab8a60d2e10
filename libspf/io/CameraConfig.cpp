#include "libspf/io/CameraConfig.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
constexpr double kDeg = M_PI / 180.0;

mrpt::poses::CPose3D poseFromArray(const double p[6])
{
	return mrpt::poses::CPose3D(p[0], p[1], p[2], p[3] * kDeg, p[4] * kDeg, p[5] * kDeg);
}

double number(const YAML::Node& n, const std::string& where)
{
	double v = 0;
	try
	{
		v = n.as<double>();
	}
	catch (const YAML::Exception&)
	{
		throw Error(where + ": not a number");
	}
	if (!std::isfinite(v)) throw Error(where + ": non-finite value");
	return v;
}

void readArray(const YAML::Node& n, double* out, std::size_t size, const std::string& where)
{
	if (!n.IsSequence() || n.size() != size)
		throw Error(where + ": expected a list of " + std::to_string(size) + " numbers");
	for (std::size_t i = 0; i < size; ++i) out[i] = number(n[i], where + "[" + std::to_string(i) + "]");
}

void readIntrinsics(const YAML::Node& n, CameraIntrinsics& c, const std::string& where)
{
	if (!n) return;
	if (!n.IsMap()) throw Error(where + ": expected a map");
	if (n["width"]) c.width = static_cast<int>(number(n["width"], where + ".width"));
	if (n["height"]) c.height = static_cast<int>(number(n["height"], where + ".height"));
	if (n["fx"]) c.fx = number(n["fx"], where + ".fx");
	if (n["fy"]) c.fy = number(n["fy"], where + ".fy");
	if (n["cx"]) c.cx = number(n["cx"], where + ".cx");
	if (n["cy"]) c.cy = number(n["cy"], where + ".cy");
	if (n["dist"]) readArray(n["dist"], c.dist, 5, where + ".dist");
	if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0))
		throw Error(where + ": width, height, fx, fy must be > 0");
}
}  // namespace

mrpt::img::TCamera CameraIntrinsics::toMrpt() const
{
	mrpt::img::TCamera cam;
	cam.ncols = static_cast<uint32_t>(width);
	cam.nrows = static_cast<uint32_t>(height);
	cam.setIntrinsicParamsFromValues(fx, fy, cx, cy);
	for (int i = 0; i < 5; ++i) cam.dist[std::size_t(i)] = dist[i];  // k1 k2 p1 p2 k3
	return cam;
}

mrpt::poses::CPose3D CameraConfig::sensorPose3D() const { return poseFromArray(sensorPose); }

mrpt::poses::CPose3D CameraConfig::intensityWrtDepth() const
{
	// MRPT's depth frame has x forward; an optical frame has z forward, x right, y down.
	const mrpt::poses::CPose3D toOptical(0, 0, 0, -90 * kDeg, 0, -90 * kDeg);
	return poseFromArray(colorFromDepth) + toOptical;
}

CameraConfig loadCameraConfig(const std::string& path)
{
	YAML::Node root;
	try
	{
		root = YAML::LoadFile(path);
	}
	catch (const YAML::BadFile&)
	{
		throw Error(path + ": cannot open camera config");
	}
	catch (const YAML::Exception& e)
	{
		throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
	}
	if (!root.IsMap()) throw Error(path + ": camera config must be a YAML map");
	CameraConfig c;
	if (root["name"]) c.name = root["name"].as<std::string>();
	readIntrinsics(root["depth"], c.depth, path + ": depth");
	readIntrinsics(root["color"], c.color, path + ": color");
	if (root["color_from_depth"]) readArray(root["color_from_depth"], c.colorFromDepth, 6, path + ": color_from_depth");
	if (root["sensor_pose"]) readArray(root["sensor_pose"], c.sensorPose, 6, path + ": sensor_pose");
	if (root["depth_units_m"]) c.depthUnits = number(root["depth_units_m"], path + ": depth_units_m");
	if (root["max_depth_m"]) c.maxDepth = number(root["max_depth_m"], path + ": max_depth_m");
	if (!(c.depthUnits > 0) || !(c.maxDepth > 0)) throw Error(path + ": depth_units_m and max_depth_m must be > 0");
	return c;
}
}  // namespace spf
