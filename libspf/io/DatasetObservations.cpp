#include "libspf/io/DatasetObservations.h"

#include <mrpt/img/CImage.h>
#include <mrpt/obs/TPixelLabelInfo.h>

#include <cmath>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
// The narrowest label storage that holds one bit per instance: 848x480 labels take 0.4 MB a
// frame at 1 byte, 3.3 MB at 8. Bit k = the instance with the k-th smallest (id mod 1000, id):
// the id order, except that class-coded ids 1000 * class + n (masks from a bag) keep the order
// of their instance numbers n, the order of the uncoded ids they were made from.
template <unsigned BYTES>
mrpt::obs::TPixelLabelInfoBase::Ptr makePixelLabels(const InstanceMask& mask)
{
	auto labels = std::make_shared<mrpt::obs::TPixelLabelInfo<BYTES>>();
	labels->setSize(mask.ids.rows, mask.ids.cols);
	std::map<std::pair<int, int>, const std::pair<const int, std::string>*> order;
	for (const auto& entry : mask.classOf) order[{entry.first % 1000, entry.first}] = &entry;
	std::map<int, uint8_t> bitOf;
	for (const auto& [key, entry] : order)
	{
		const auto bit = static_cast<uint8_t>(bitOf.size());
		bitOf[entry->first] = bit;
		labels->setLabelName(bit, entry->second + "/" + std::to_string(entry->first));
	}
	for (int r = 0; r < mask.ids.rows; ++r)
	{
		const auto* row = mask.ids.ptr<uint16_t>(r);
		for (int c = 0; c < mask.ids.cols; ++c)
			if (row[c] != 0) labels->setLabel(r, c, bitOf.at(row[c]));
	}
	return labels;
}
}  // namespace

mrpt::obs::CObservation2DRangeScan::Ptr makeScanObservation(
	const LidarScanCsv& scan, const mrpt::poses::CPose3D& extrinsic, mrpt::Clock::time_point t, float stdError)
{
	const std::size_t n = scan.ranges.size();
	if (n < 2) throw Error("LiDAR scan with fewer than 2 beams");
	auto obs = mrpt::obs::CObservation2DRangeScan::Create();
	obs->sensorLabel = "LIDAR";
	obs->timestamp = t;
	const double aperture = double(n - 1) * scan.angleIncrement;
	obs->aperture = static_cast<float>(aperture);
	obs->rightToLeft = true;
	obs->maxRange = static_cast<float>(scan.rangeMax);
	obs->stdError = stdError;
	obs->beamAperture = static_cast<float>(scan.angleIncrement);
	obs->sensorPose = extrinsic + mrpt::poses::CPose3D(0, 0, 0, scan.angleMin + 0.5 * aperture, 0, 0);
	obs->resizeScan(n);
	const bool withIntensity = scan.intensities.size() == n;
	obs->setScanHasIntensity(withIntensity);
	for (std::size_t i = 0; i < n; ++i)
	{
		const float r = scan.ranges[i];
		const bool valid = std::isfinite(r) && r >= scan.rangeMin && r <= scan.rangeMax;
		obs->setScanRange(i, std::isfinite(r) ? r : 0.0f);	// no NaN in the rawlog
		obs->setScanRangeValidity(i, valid);
		if (withIntensity) obs->setScanIntensity(i, static_cast<int>(std::lround(scan.intensities[i])));
	}
	return obs;
}

mrpt::obs::CObservationOdometry::Ptr makeOdometryObservation(double x, double y, double yaw, mrpt::Clock::time_point t)
{
	auto obs = mrpt::obs::CObservationOdometry::Create();
	obs->sensorLabel = "ODOMETRY";
	obs->timestamp = t;
	obs->odometry = mrpt::poses::CPose2D(x, y, yaw);
	obs->hasEncodersInfo = false;
	obs->hasVelocities = false;
	return obs;
}

mrpt::obs::CObservation3DRangeScan::Ptr makeRgbdObservation(
	const cv::Mat& depth, const cv::Mat& color, const InstanceMask* mask, const CameraConfig& camera,
	mrpt::Clock::time_point t)
{
	if (depth.type() != CV_16UC1) throw Error("depth image must be 16-bit single-channel");
	if (depth.cols != camera.depth.width || depth.rows != camera.depth.height)
		throw Error(
			"depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + ", camera '" +
			camera.name + "' expects " + std::to_string(camera.depth.width) + "x" + std::to_string(camera.depth.height));
	auto obs = mrpt::obs::CObservation3DRangeScan::Create();
	obs->sensorLabel = "CAMERA";
	obs->timestamp = t;
	obs->sensorPose = camera.sensorPose3D();
	obs->maxRange = static_cast<float>(camera.maxDepth);
	obs->range_is_depth = true;
	obs->hasRangeImage = true;
	obs->rangeUnits = static_cast<float>(camera.depthUnits);
	obs->rangeImage_setSize(depth.rows, depth.cols);
	for (int r = 0; r < depth.rows; ++r)
	{
		const auto* row = depth.ptr<uint16_t>(r);
		for (int c = 0; c < depth.cols; ++c) obs->rangeImage(r, c) = row[c];
	}
	obs->cameraParams = camera.depth.toMrpt();
	obs->cameraParamsIntensity = camera.color.toMrpt();
	obs->relativePoseIntensityWRTDepth = camera.intensityWrtDepth();
	if (!color.empty())
	{
		if (color.type() != CV_8UC3) throw Error("colour image must be 8-bit, 3 channels");
		if (color.cols != camera.color.width || color.rows != camera.color.height)
			throw Error(
				"colour image is " + std::to_string(color.cols) + "x" + std::to_string(color.rows) + ", camera '" +
				camera.name + "' expects " + std::to_string(camera.color.width) + "x" +
				std::to_string(camera.color.height));
		obs->hasIntensityImage = true;
		obs->intensityImageChannel = mrpt::obs::CObservation3DRangeScan::CH_VISIBLE;
		obs->intensityImage = mrpt::img::CImage(color, mrpt::img::DEEP_COPY);
	}
	if (mask)
	{
		if (mask->ids.type() != CV_16UC1 || mask->ids.size() != depth.size())
			throw Error("instance mask must be single-channel and the size of the depth image");
		if (mask->classOf.size() > std::size_t(kMaxMaskInstances))
			throw Error(
				"instance mask has " + std::to_string(mask->classOf.size()) + " instances, at most " +
				std::to_string(kMaxMaskInstances) + " are supported");
		const std::size_t n = mask->classOf.size();
		if (n <= 8) obs->pixelLabels = makePixelLabels<1>(*mask);
		else if (n <= 16) obs->pixelLabels = makePixelLabels<2>(*mask);
		else if (n <= 32) obs->pixelLabels = makePixelLabels<4>(*mask);
		else obs->pixelLabels = makePixelLabels<8>(*mask);
	}
	return obs;
}
}  // namespace spf
