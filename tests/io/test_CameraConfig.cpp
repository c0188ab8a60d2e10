#include <catch2/catch.hpp>

#include <fstream>

#include "libspf/core/Error.h"
#include "libspf/io/CameraConfig.h"
#include "tests/support/TempPath.h"

TEST_CASE("Camera config: cfg/camera/d435i.yaml matches the built-in defaults", "[io]")
{
	const auto c = spf::loadCameraConfig(std::string(SPF_SOURCE_DIR) + "/cfg/camera/d435i.yaml");
	const spf::CameraConfig d;
	CHECK(c.depth.width == 848);
	CHECK(c.depth.height == 480);
	CHECK(c.depth.fx == 419.92);
	CHECK(c.depth.fy == 419.92);
	CHECK(c.depth.cx == 426.27);
	CHECK(c.depth.cy == 241.27);
	CHECK(c.depth.fx == d.depth.fx);
	CHECK(c.color.width == d.color.width);
	CHECK(c.color.fx == d.color.fx);
	CHECK(c.color.cx == d.color.cx);
	CHECK(c.depthUnits == d.depthUnits);
	const auto cam = c.depth.toMrpt();
	CHECK(cam.fx() == 419.92);
	CHECK(cam.cy() == 241.27);
	CHECK(cam.ncols == 848u);
}

TEST_CASE("Camera config: overrides and errors", "[io]")
{
	const std::string path = spf::test::scratchPath("camera_test.yaml");
	std::ofstream(path) << "color:\n  width: 640\n  height: 480\n  fx: 600\n  fy: 601\n  cx: 320\n  cy: 240\n"
						   "sensor_pose: [0.2, 0, 0.5, 0, 10, 0]\n";
	const auto c = spf::loadCameraConfig(path);
	CHECK(c.color.width == 640);
	CHECK(c.color.fy == 601);
	CHECK(c.depth.fx == 419.92);  // untouched
	CHECK(c.sensorPose3D().x() == Approx(0.2));
	CHECK(c.sensorPose3D().pitch() == Approx(10 * M_PI / 180));

	std::ofstream(path) << "depth:\n  fx: abc\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("[depth]: 'fx' must be a number"));
	std::ofstream(path) << "sensor_pose: [1, 2]\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("'sensor_pose' must be a list of 6 numbers"));
	std::ofstream(path) << "depth: [unclosed\n";
	CHECK_THROWS_AS(spf::loadCameraConfig(path), spf::Error);
	CHECK_THROWS_WITH(
		spf::loadCameraConfig(spf::test::scratchPath("no_such_camera.yaml")), Catch::Contains("not found"));
	std::ofstream(path) << "depth:\n  fx: 400\n  focal: 3\n";  // unknown keys are errors, not ignored
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("[depth]: unknown key 'focal'"));
	std::ofstream(path) << "depthUnitsM: 0.001\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("unknown key 'depthUnitsM' (keys are snake_case: 'depth_units_m')"));
	// Values outside their stated ranges (before: accepted, a 2^31-pixel image or a NaN pose
	// reached the importer).
	std::ofstream(path) << "depth:\n  width: 2147483647\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("[depth]: width and height must be in [1, 16384]"));
	std::ofstream(path) << "color:\n  cx: 5000\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("[color]: the principal point"));
	std::ofstream(path) << "depth:\n  fx: 1e300\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("fx and fy must be in (0, 10^6)"));
	std::ofstream(path) << "sensor_pose: [1e300, 0, 0, 0, 0, 0]\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("'sensor_pose': x, y, z must be in [-100, 100] m"));
	std::ofstream(path) << "color_from_depth: [0, 0, 0, 720.5, 0, 0]\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("'color_from_depth': yaw, pitch, roll"));
	std::ofstream(path) << "max_depth_m: 1e9\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("max_depth_m must be in (0, 1000] m"));
	std::ofstream(path) << "depth_units_m: 2\n";
	CHECK_THROWS_WITH(spf::loadCameraConfig(path), Catch::Contains("depth_units_m must be in (0, 1] m"));
}
