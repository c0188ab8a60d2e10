#include <catch2/catch.hpp>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <opencv2/core.hpp>

#include <algorithm>

#include "libspf/core/Error.h"
#include "libspf/io/CameraConfig.h"
#include "libspf/io/CompressedFrames.h"
#include "libspf/io/DatasetObservations.h"

namespace
{
std::vector<unsigned char> serialized(const mrpt::serialization::CSerializable& obj)
{
	mrpt::io::CMemoryStream mem;
	mrpt::serialization::archiveFrom(mem) << obj;
	const auto* data = static_cast<const unsigned char*>(mem.getRawBufferData());
	return {data, data + mem.getTotalBytesCount()};
}

// A frame with an odometry and an RGB-D observation: a depth ramp, a colour gradient and a
// mask of two instances.
spf::RawlogFrame cameraFrame(double t)
{
	const spf::CameraConfig cam;
	const auto stamp = mrpt::Clock::fromDouble(t);
	cv::Mat depth(cam.depth.height, cam.depth.width, CV_16UC1, cv::Scalar(0));
	for (int r = 0; r < depth.rows; ++r)
		for (int c = 0; c < depth.cols; c += 2) depth.at<uint16_t>(r, c) = uint16_t(500 + 3 * r + c);
	cv::Mat color(cam.color.height, cam.color.width, CV_8UC3, cv::Scalar(10, 20, 30));
	spf::InstanceMask mask;
	mask.ids = cv::Mat(depth.size(), CV_16UC1, cv::Scalar(0));
	mask.ids(cv::Rect(100, 100, 40, 200)).setTo(3);
	mask.ids(cv::Rect(400, 50, 30, 300)).setTo(7);
	mask.classOf = {{3, "trunk"}, {7, "pole"}};
	spf::RawlogFrame f;
	f.timestamp = stamp;
	f.odometry = spf::makeOdometryObservation(t, 0.5 * t, 0.1, stamp);
	f.camera = spf::makeRgbdObservation(depth, color, &mask, cam, stamp);
	return f;
}
}  // namespace

TEST_CASE("CompressedFrames: a frame taken back is the frame given, its camera observation byte for byte", "[io]")
{
	spf::CompressedFrames held;
	const spf::RawlogFrame a = cameraFrame(10), b = cameraFrame(11);
	spf::RawlogFrame noCamera;
	noCamera.timestamp = mrpt::Clock::fromDouble(12);
	noCamera.odometry = spf::makeOdometryObservation(1, 2, 3, noCamera.timestamp);
	held.push_back(a);
	held.push_back(noCamera);
	held.push_back(b);
	REQUIRE(held.size() == 3);

	for (const auto& [k, given] : {std::pair<std::size_t, const spf::RawlogFrame*>{0, &a}, {2, &b}})
	{
		const spf::RawlogFrame back = held.at(k);
		CHECK(back.timestamp == given->timestamp);
		CHECK(back.odometry == given->odometry);  // kept as it is
		REQUIRE(back.camera);
		CHECK(back.camera != given->camera);  // restored: an object of its own
		const auto restored = serialized(*back.camera), original = serialized(*given->camera);
		CHECK(restored.size() == original.size());
		CHECK(std::mismatch(restored.begin(), restored.end(), original.begin(), original.end()).first - restored.begin() ==
			long(restored.size()));  // no byte differs (an offset, not megabytes, if one does)
		CHECK(back.camera->pixelLabels->getLabelName(0) == given->camera->pixelLabels->getLabelName(0));
	}
	const spf::RawlogFrame back = held.at(1);
	CHECK_FALSE(back.camera);
	CHECK(back.odometry == noCamera.odometry);
	CHECK_THROWS_AS(held.at(3), std::out_of_range);

	// What is held is much smaller than the observations (a mostly regular depth image and
	// flat colour compress well); the count is what push_back added.
	const std::size_t raw = serialized(*a.camera).size() + serialized(*b.camera).size();
	CHECK(held.compressedCameraBytes() > 0);
	CHECK(held.compressedCameraBytes() < raw / 5);
}
