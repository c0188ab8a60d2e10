#include <catch2/catch.hpp>

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/io/DatasetObservations.h"

namespace
{
double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }
}  // namespace

TEST_CASE("Scan observation: beam angles for any angle_min and a rotated extrinsic", "[obs]")
{
	// A 180-degree front scanner, -90..+90 deg in 1-degree steps, mounted yawed by 30 deg.
	spf::LidarScanCsv csv;
	csv.angleMin = -M_PI / 2;
	csv.angleIncrement = M_PI / 180;
	csv.angleMax = M_PI / 2;
	csv.rangeMin = 0.5;
	csv.rangeMax = 20;
	for (int i = 0; i < 181; ++i) csv.ranges.push_back(i == 5 ? 0.2f : i == 6 ? 25.0f : i == 7 ? NAN : 3.0f);
	const mrpt::poses::CPose3D extrinsic(0.1, 0.2, 0.3, 30 * M_PI / 180, 0, 0);
	const auto t = mrpt::Clock::fromDouble(1.0e9 + 1);
	const auto scan = spf::makeScanObservation(csv, extrinsic, t);
	REQUIRE(scan->getScanSize() == 181);
	CHECK(scan->aperture == Approx(M_PI));
	CHECK(scan->sensorPose.x() == Approx(0.1));
	CHECK(scan->sensorPose.z() == Approx(0.3));
	for (int i : {0, 45, 90, 180})
		CHECK(angleDiff(scan->sensorPose.yaw() + scan->getScanAngle(i), 30 * M_PI / 180 + csv.angle(i)) < 1e-6);
	CHECK_FALSE(scan->getScanRangeValidity(5));	 // below range_min
	CHECK_FALSE(scan->getScanRangeValidity(6));	 // beyond range_max
	CHECK_FALSE(scan->getScanRangeValidity(7));	 // NaN
	CHECK(scan->getScanRange(7) == 0.0f);
	CHECK(scan->getScanRangeValidity(8));
	CHECK(scan->maxRange == 20.0f);
	CHECK(scan->timestamp == t);
	CHECK(scan->sensorLabel == "LIDAR");
}

TEST_CASE("Odometry observation: absolute planar pose", "[obs]")
{
	const auto o = spf::makeOdometryObservation(1.5, -2.0, 3.0, mrpt::Clock::fromDouble(1.0e9));
	CHECK(o->sensorLabel == "ODOMETRY");
	CHECK(o->odometry.x() == 1.5);
	CHECK(o->odometry.phi() == Approx(3.0));
}

TEST_CASE("RGB-D observation: size checks", "[obs]")
{
	spf::CameraConfig cam;
	const auto t = mrpt::Clock::fromDouble(1.0e9);
	cv::Mat depth(480, 848, CV_16UC1, cv::Scalar(1000));
	const auto ok = spf::makeRgbdObservation(depth, cv::Mat(), nullptr, cam, t);
	CHECK(ok->sensorLabel == "CAMERA");
	CHECK(ok->rangeImage(0, 0) == 1000);
	CHECK_FALSE(ok->hasIntensityImage);
	CHECK_THROWS_AS(spf::makeRgbdObservation(cv::Mat(480, 848, CV_8UC1), cv::Mat(), nullptr, cam, t), spf::Error);
	CHECK_THROWS_AS(
		spf::makeRgbdObservation(depth, cv::Mat(10, 10, CV_8UC3), nullptr, cam, t), spf::Error);
	spf::InstanceMask many;
	many.ids = cv::Mat(480, 848, CV_16UC1, cv::Scalar(0));
	for (int id = 1; id <= 65; ++id) many.classOf[id] = "trunk";
	CHECK_THROWS_WITH(spf::makeRgbdObservation(depth, cv::Mat(), &many, cam, t), Catch::Contains("at most 64"));
}
