#include "libspf/io/CameraConfig.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"

namespace spf
{
namespace
{
constexpr double kDeg = M_PI / 180.0;
constexpr int kMaxSide = 16384;	 //!< pixels per image side

mrpt::poses::CPose3D poseFromArray(const double p[6])
{
	return mrpt::poses::CPose3D(p[0], p[1], p[2], p[3] * kDeg, p[4] * kDeg, p[5] * kDeg);
}

void readArray(YamlSection& y, const std::string& key, double* out, std::size_t size)
{
	const std::vector<double> v = y.getNumbers(key, size, std::vector<double>(out, out + size));
	std::copy(v.begin(), v.end(), out);
}

void readIntrinsics(YamlSection y, CameraIntrinsics& c)
{
	readPinholeIntrinsics(y, c);
	readArray(y, "dist", c.dist, 5);
	y.finish();
	if (c.width <= 0 || c.height <= 0 || c.width > kMaxSide || c.height > kMaxSide)
		y.fail("width and height must be in [1, " + std::to_string(kMaxSide) + "] pixels");
	if (!(c.fx > 0 && c.fx < 1e6) || !(c.fy > 0 && c.fy < 1e6)) y.fail("fx and fy must be in (0, 10^6) pixels");
	if (!(c.cx >= 0 && c.cx <= c.width) || !(c.cy >= 0 && c.cy <= c.height))
		y.fail("the principal point (cx, cy) must lie in the image: cx in [0, width], cy in [0, height]");
	for (const double d : c.dist)
		if (!(std::abs(d) <= 1e3)) y.fail("dist coefficients must be in [-1000, 1000]");
}

void checkPose(const YamlSection& y, const std::string& key, const double p[6])
{
	for (int i = 0; i < 3; ++i)
		if (!(std::abs(p[i]) <= 100)) y.fail("'" + key + "': x, y, z must be in [-100, 100] m");
	for (int i = 3; i < 6; ++i)
		if (!(std::abs(p[i]) <= 360)) y.fail("'" + key + "': yaw, pitch, roll must be in [-360, 360] deg");
}
}  // namespace

void readPinholeIntrinsics(YamlSection& y, CameraIntrinsics& c)
{
	c.width = y.getInt("width", c.width);
	c.height = y.getInt("height", c.height);
	c.fx = y.getDouble("fx", c.fx);
	c.fy = y.getDouble("fy", c.fy);
	c.cx = y.getDouble("cx", c.cx);
	c.cy = y.getDouble("cy", c.cy);
}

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
	YamlSection y = YamlSection::fromFile(path);
	CameraConfig c;
	c.name = y.getString("name", c.name);
	readIntrinsics(y.section("depth"), c.depth);
	readIntrinsics(y.section("color"), c.color);
	readArray(y, "color_from_depth", c.colorFromDepth, 6);
	readArray(y, "sensor_pose", c.sensorPose, 6);
	c.depthUnits = y.getDouble("depth_units_m", c.depthUnits);
	c.maxDepth = y.getDouble("max_depth_m", c.maxDepth);
	y.finish();
	checkPose(y, "color_from_depth", c.colorFromDepth);
	checkPose(y, "sensor_pose", c.sensorPose);
	if (!(c.depthUnits > 0 && c.depthUnits <= 1)) y.fail("depth_units_m must be in (0, 1] m");
	if (!(c.maxDepth > 0 && c.maxDepth <= 1000)) y.fail("max_depth_m must be in (0, 1000] m");
	return c;
}
}  // namespace spf
