#pragma once
// Test helper: two rawlogs of one recording hold the same sensor observations (a simulator's
// own rawlog and an import of what it exported: a dataset folder, or a ROS bag of it), compared
// exactly (==, no tolerance), field by field:
// LIDAR: timestamp, beam count, aperture, direction, max range, sensor pose (matrix and
// translation), validity and range of every beam, and the beam aperture (exact, or to float32
// where the scan came through a ROS LaserScan, whose angle increment is a float32);
// ODOMETRY: timestamp and pose; GPS (optional): timestamp, position, stated sigma, quality;
// CAMERA: timestamp, depth image, depth units, max range, sensor pose, both intrinsics
// (size, fx, fy, cx, cy, distortion), colour-to-depth pose, and the pixel labels: for every
// label bit the same class and the same pixels (instance ids may be renumbered on the way,
// classes, order and pixels may not).

#include <catch2/catch.hpp>

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/TPixelLabelInfo.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "libspf/obs/GpsFix.h"

namespace spf::test
{
using ObservationsByLabel = std::map<std::string, std::vector<mrpt::obs::CObservation::Ptr>>;

inline ObservationsByLabel byLabel(const std::vector<mrpt::obs::CObservation::Ptr>& v)
{
	ObservationsByLabel out;
	for (const auto& o : v) out[o->sensorLabel].push_back(o);
	return out;
}

struct Comparison
{
	bool gps = true;  //!< compare the GPS fixes too (not when one side degraded the RTK itself)
	bool beamApertureFloat32 = false;  //!< the scans came through a ROS LaserScan (float32 increment)
};

/** The same pose, bit for bit: rotation matrix and translation. */
inline bool samePose(const mrpt::poses::CPose3D& a, const mrpt::poses::CPose3D& b)
{
	return a.getHomogeneousMatrixVal<mrpt::math::CMatrixDouble44>() ==
		   b.getHomogeneousMatrixVal<mrpt::math::CMatrixDouble44>();
}

inline bool sameCamera(const mrpt::img::TCamera& a, const mrpt::img::TCamera& b)
{
	return a.ncols == b.ncols && a.nrows == b.nrows && a.fx() == b.fx() && a.fy() == b.fy() && a.cx() == b.cx() &&
		   a.cy() == b.cy() && a.dist == b.dist;
}

/** Bitfield of every pixel, whatever the label storage width. */
inline std::vector<std::uint64_t> labelBits(const mrpt::obs::TPixelLabelInfoBase& base)
{
	std::vector<std::uint64_t> out;
	auto read = [&](const auto* p) {
		if (!p) return false;
		for (int r = 0; r < int(p->pixelLabels.rows()); ++r)
			for (int c = 0; c < int(p->pixelLabels.cols()); ++c) out.push_back(std::uint64_t(p->pixelLabels(r, c)));
		return true;
	};
	using namespace mrpt::obs;
	if (!read(dynamic_cast<const TPixelLabelInfo<1>*>(&base)) && !read(dynamic_cast<const TPixelLabelInfo<2>*>(&base)) &&
		!read(dynamic_cast<const TPixelLabelInfo<4>*>(&base)))
		read(dynamic_cast<const TPixelLabelInfo<8>*>(&base));
	return out;
}

/** CHECKs that `b` holds exactly the LIDAR, ODOMETRY, CAMERA (and GPS) observations of `a`. */
inline void checkSameSensorObservations(ObservationsByLabel& a, ObservationsByLabel& b, Comparison cmp = {})
{
	REQUIRE(a["LIDAR"].size() == b["LIDAR"].size());
	REQUIRE(a["ODOMETRY"].size() == b["ODOMETRY"].size());
	REQUIRE(a["CAMERA"].size() == b["CAMERA"].size());
	std::size_t differingBeams = 0, differingScans = 0;
	for (std::size_t i = 0; i < a["LIDAR"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservation2DRangeScan&>(*a["LIDAR"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservation2DRangeScan&>(*b["LIDAR"][i]);
		REQUIRE(x.getScanSize() == y.getScanSize());
		const bool beamAperture = cmp.beamApertureFloat32
									  ? std::abs(x.beamAperture - y.beamAperture) <= std::nextafter(x.beamAperture, 1e9f) - x.beamAperture
									  : x.beamAperture == y.beamAperture;
		differingScans += !(x.timestamp == y.timestamp && x.aperture == y.aperture && x.rightToLeft == y.rightToLeft &&
							x.maxRange == y.maxRange && samePose(x.sensorPose, y.sensorPose) && beamAperture);
		for (std::size_t k = 0; k < x.getScanSize(); ++k)
			differingBeams += x.getScanRangeValidity(k) != y.getScanRangeValidity(k) || x.getScanRange(k) != y.getScanRange(k);
	}
	CHECK(differingScans == 0);
	CHECK(differingBeams == 0);
	std::size_t differingOdometry = 0;
	for (std::size_t i = 0; i < a["ODOMETRY"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservationOdometry&>(*a["ODOMETRY"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservationOdometry&>(*b["ODOMETRY"][i]);
		differingOdometry += !(x.timestamp == y.timestamp && x.odometry.x() == y.odometry.x() &&
							   x.odometry.y() == y.odometry.y() && x.odometry.phi() == y.odometry.phi());
	}
	CHECK(differingOdometry == 0);
	if (cmp.gps)
	{
		REQUIRE(a["GPS"].size() == b["GPS"].size());
		std::size_t differingFixes = 0;
		for (std::size_t i = 0; i < a["GPS"].size(); ++i)
		{
			const auto fx = spf::readGpsFix(dynamic_cast<const mrpt::obs::CObservationGPS&>(*a["GPS"][i]), 1.0);
			const auto fy = spf::readGpsFix(dynamic_cast<const mrpt::obs::CObservationGPS&>(*b["GPS"][i]), 1.0);
			REQUIRE(fx);
			REQUIRE(fy);
			differingFixes += !(a["GPS"][i]->timestamp == b["GPS"][i]->timestamp &&
								fx->position.lat_deg == fy->position.lat_deg &&
								fx->position.lon_deg == fy->position.lon_deg &&
								fx->position.height_m == fy->position.height_m && fx->sigma_m == fy->sigma_m &&
								fx->fixQuality == fy->fixQuality);
		}
		CHECK(differingFixes == 0);
	}
	long labelledPixels = 0;
	std::size_t differingCameras = 0, differingLabels = 0;
	for (std::size_t i = 0; i < a["CAMERA"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*a["CAMERA"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*b["CAMERA"][i]);
		differingCameras += !(x.timestamp == y.timestamp && x.rangeImage == y.rangeImage &&
							  x.rangeUnits == y.rangeUnits && x.maxRange == y.maxRange &&
							  samePose(x.sensorPose, y.sensorPose) && sameCamera(x.cameraParams, y.cameraParams) &&
							  sameCamera(x.cameraParamsIntensity, y.cameraParamsIntensity) &&
							  samePose(x.relativePoseIntensityWRTDepth, y.relativePoseIntensityWRTDepth));
		REQUIRE(x.hasPixelLabels() == y.hasPixelLabels());
		if (!x.hasPixelLabels()) continue;
		std::map<int, std::string> cx, cy;	// label bit -> class
		for (const auto& [bit, name] : x.pixelLabels->pixelLabelNames) cx[bit] = name.substr(0, name.find('/'));
		for (const auto& [bit, name] : y.pixelLabels->pixelLabelNames) cy[bit] = name.substr(0, name.find('/'));
		const auto bx = labelBits(*x.pixelLabels), by = labelBits(*y.pixelLabels);
		differingLabels += cx != cy || bx != by;
		for (const auto v : bx) labelledPixels += v != 0;
	}
	CHECK(differingCameras == 0);
	CHECK(differingLabels == 0);
	if (!a["CAMERA"].empty()) CHECK(labelledPixels > 1000);
}
}  // namespace spf::test
