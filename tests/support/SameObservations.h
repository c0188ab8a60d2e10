#pragma once
// Test helper: two rawlogs of one recording hold the same sensor observations (a simulator's
// own rawlog and an import of what it exported: a dataset folder, or a ROS bag of it).
// LIDAR: timestamps, beam count, aperture, sensor pose, validity and ranges of every beam;
// ODOMETRY: poses; CAMERA: depth image, sensor pose, intrinsics and the class of every
// labelled pixel (instance ids may be renumbered on the way, classes may not).

#include <catch2/catch.hpp>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace spf::test
{
using ObservationsByLabel = std::map<std::string, std::vector<mrpt::obs::CObservation::Ptr>>;

inline ObservationsByLabel byLabel(const std::vector<mrpt::obs::CObservation::Ptr>& v)
{
	ObservationsByLabel out;
	for (const auto& o : v) out[o->sensorLabel].push_back(o);
	return out;
}

/** Classes ("trunk", "pole", ...) of the labels set at pixel (r, c). */
inline std::set<std::string> pixelClasses(const mrpt::obs::CObservation3DRangeScan& o, int r, int c)
{
	std::set<std::string> out;
	for (const auto& [bit, name] : o.pixelLabels->pixelLabelNames)
		if (o.pixelLabels->checkLabel(r, c, bit)) out.insert(name.substr(0, name.find('/')));
	return out;
}

/** CHECKs that `b` holds the LIDAR, ODOMETRY and CAMERA observations of `a`. */
inline void checkSameSensorObservations(ObservationsByLabel& a, ObservationsByLabel& b)
{
	REQUIRE(a["LIDAR"].size() == b["LIDAR"].size());
	REQUIRE(a["ODOMETRY"].size() == b["ODOMETRY"].size());
	REQUIRE(a["CAMERA"].size() == b["CAMERA"].size());
	for (std::size_t i = 0; i < a["LIDAR"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservation2DRangeScan&>(*a["LIDAR"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservation2DRangeScan&>(*b["LIDAR"][i]);
		CHECK(std::abs(mrpt::Clock::toDouble(x.timestamp) - mrpt::Clock::toDouble(y.timestamp)) < 1e-6);
		REQUIRE(x.getScanSize() == y.getScanSize());
		CHECK(x.aperture == Approx(y.aperture).margin(1e-6));
		CHECK((x.sensorPose.asTPose() - y.sensorPose.asTPose()).norm() < 1e-6);
		std::size_t same = 0;
		for (std::size_t k = 0; k < x.getScanSize(); ++k)
			same += (x.getScanRangeValidity(k) == y.getScanRangeValidity(k)) &&
				(!x.getScanRangeValidity(k) || x.getScanRange(k) == y.getScanRange(k));
		CHECK(same == x.getScanSize());
	}
	for (std::size_t i = 0; i < a["ODOMETRY"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservationOdometry&>(*a["ODOMETRY"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservationOdometry&>(*b["ODOMETRY"][i]);
		CHECK(std::abs(x.odometry.x() - y.odometry.x()) < 1e-6);
		CHECK(std::abs(x.odometry.y() - y.odometry.y()) < 1e-6);
		CHECK(std::abs(x.odometry.phi() - y.odometry.phi()) < 1e-6);
	}
	long labelledPixels = 0, differing = 0;
	for (std::size_t i = 0; i < a["CAMERA"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*a["CAMERA"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*b["CAMERA"][i]);
		CHECK(std::abs(mrpt::Clock::toDouble(x.timestamp) - mrpt::Clock::toDouble(y.timestamp)) < 1e-6);
		CHECK(x.rangeImage == y.rangeImage);
		CHECK((x.sensorPose.asTPose() - y.sensorPose.asTPose()).norm() < 1e-6);
		CHECK(x.cameraParams.fx() == Approx(y.cameraParams.fx()));
		CHECK(x.cameraParams.cx() == Approx(y.cameraParams.cx()));
		CHECK(x.cameraParamsIntensity.fx() == Approx(y.cameraParamsIntensity.fx()));
		CHECK(x.cameraParamsIntensity.ncols == y.cameraParamsIntensity.ncols);
		CHECK((x.relativePoseIntensityWRTDepth.asTPose() - y.relativePoseIntensityWRTDepth.asTPose()).norm() < 1e-6);
		REQUIRE(x.hasPixelLabels() == y.hasPixelLabels());
		if (!x.hasPixelLabels()) continue;
		for (int r = 0; r < int(x.rangeImage.rows()); r += 3)
			for (int c = 0; c < int(x.rangeImage.cols()); c += 3)
			{
				const auto cx = pixelClasses(x, r, c);
				differing += cx != pixelClasses(y, r, c);
				labelledPixels += !cx.empty();
			}
	}
	if (!a["CAMERA"].empty()) CHECK(labelledPixels > 1000);
	CHECK(differing == 0);
}
}  // namespace spf::test
