#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

#include "libspf/core/Error.h"
#include "libspf/io/InstanceMaskFile.h"
#include "tests/support/TempPath.h"

namespace fs = std::filesystem;

namespace
{
std::string maskDir(const std::string& name)
{
	const std::string dir = spf::test::scratchPath("synthetic/masks_") + name;
	fs::remove_all(dir);
	fs::create_directories(dir);
	return dir;
}

cv::Mat twoInstances(int a, int b)
{
	cv::Mat m(48, 64, CV_16UC1, cv::Scalar(0));
	m(cv::Rect(1, 1, 4, 4)).setTo(a);
	m(cv::Rect(20, 20, 4, 4)).setTo(b);
	return m;
}
}  // namespace

TEST_CASE("Instance mask file: class from the sidecar, classes.csv or the id code", "[io]")
{
	SECTION("sidecar, either header")
	{
		const auto dir = maskDir("sidecar");
		REQUIRE(cv::imwrite(dir + "/mask_00001.png", twoInstances(3, 7)));
		std::ofstream(dir + "/mask_00001.csv") << "id,class,score\n3,trunk,0.9\n7,post,0.8\n";
		auto m = spf::readInstanceMaskFile(dir + "/mask_00001.png");
		REQUIRE(m.classOf.size() == 2);
		CHECK(m.classOf[3] == "trunk");
		CHECK(m.classOf[7] == "pole");	// "post" is a pole
		CHECK(m.ids.at<uint16_t>(2, 2) == 3);
		std::ofstream(dir + "/mask_00001.csv") << "instance,class\n3,pole\n";
		m = spf::readInstanceMaskFile(dir + "/mask_00001.png");
		CHECK(m.classOf[3] == "pole");
		CHECK(m.classOf[7] == "instance");	// not in the table
	}
	SECTION("folder-wide classes.csv")
	{
		const auto dir = maskDir("shared");
		REQUIRE(cv::imwrite(dir + "/mask_00002.png", twoInstances(1, 2)));
		std::ofstream(dir + "/classes.csv") << "id,class\n1,trunk\n2,pole\n";
		const auto m = spf::readInstanceMaskFile(dir + "/mask_00002.png");
		CHECK(m.classOf.at(1) == "trunk");
		CHECK(m.classOf.at(2) == "pole");
	}
	SECTION("ids encoded as 1000 * class + k without a table")
	{
		const auto dir = maskDir("coded");
		REQUIRE(cv::imwrite(dir + "/mask_00003.png", twoInstances(1001, 2002)));
		const auto m = spf::readInstanceMaskFile(dir + "/mask_00003.png");
		CHECK(m.classOf.at(1001) == "trunk");
		CHECK(m.classOf.at(2002) == "pole");
		REQUIRE(cv::imwrite(dir + "/mask_00004.png", twoInstances(4, 5)));
		CHECK(spf::readInstanceMaskFile(dir + "/mask_00004.png").classOf.at(4) == "instance");
	}
	SECTION("errors name the file and line")
	{
		const auto dir = maskDir("bad");
		REQUIRE(cv::imwrite(dir + "/rgb.png", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3))));
		CHECK_THROWS_WITH(spf::readInstanceMaskFile(dir + "/rgb.png"), Catch::Contains("single-channel"));
		std::ofstream(dir + "/broken.png") << "not a png";
		CHECK_THROWS_WITH(spf::readInstanceMaskFile(dir + "/broken.png"), Catch::Contains("broken.png: cannot decode"));
		REQUIRE(cv::imwrite(dir + "/m.png", twoInstances(1, 2)));
		std::ofstream(dir + "/m.csv") << "id,class\n1,trunk\nx,pole\n";
		CHECK_THROWS_WITH(spf::readInstanceMaskFile(dir + "/m.png"), Catch::Contains("m.csv:3:"));
		std::ofstream(dir + "/m.csv") << "1\n";
		CHECK_THROWS_WITH(spf::readInstanceMaskFile(dir + "/m.png"), Catch::Contains("m.csv:1: expected"));
	}
}
