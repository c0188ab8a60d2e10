#include <catch2/catch.hpp>

#include <regex>

#include "SyntheticDataset.h"

using namespace spf::test;

// The stock MRPT tool (package mrpt-apps) must read our rawlogs completely: it stops at the
// first unreadable object as if at the end of the file, so check its counts, not its exit code.
TEST_CASE("rawlog-edit --info lists every sensor with the expected counts", "[io]")
{
	auto d = lShapedDataset("rawlog_edit", 6, 3, 6);  // 15 frames
	d.write();
	// Two frames with RGB-D images and an instance mask (pixelLabels must be readable too).
	fs::create_directories(d.dir + "/depth");
	fs::create_directories(d.dir + "/rgb");
	fs::create_directories(d.dir + "/masks");
	for (const char* idx : {"00101", "00104"})
	{
		REQUIRE(cv::imwrite(d.dir + "/depth/depth_" + idx + ".png", cv::Mat(480, 848, CV_16UC1, cv::Scalar(1500))));
		REQUIRE(cv::imwrite(d.dir + "/rgb/rgb_" + idx + ".png", cv::Mat(720, 1280, CV_8UC3, cv::Scalar(1, 2, 3))));
		cv::Mat mask(480, 848, CV_8UC1, cv::Scalar(0));
		mask(cv::Rect(10, 10, 5, 5)).setTo(2);
		REQUIRE(cv::imwrite(d.dir + "/masks/mask_" + idx + ".png", mask));
	}
	const std::string rawlog = d.dir + "/run.rawlog";
	const auto imp = runCli("import " + quote(d.dir) + " -o " + quote(rawlog) + " --gps-noise gm --seed 4 --odom-yaw-offset 0");
	REQUIRE(imp.exitCode == 0);

	const std::string lib = std::string(SPF_BINARY_DIR) + "/libspf/libspf.so";
	REQUIRE(fs::exists(lib));
	const std::string out = d.dir + "/info.txt";
	const std::string cmd = "rawlog-edit -p " + quote(lib) + " --info -i " + quote(rawlog) + " >" + quote(out) + " 2>&1";
	const int rc = std::system(cmd.c_str());
	const std::string info = slurp(out);
	INFO(info);
	REQUIRE(WIFEXITED(rc));
	REQUIRE(WEXITSTATUS(rc) != 127);  // the tool must be installed (scripts/setup.sh: mrpt-apps)

	std::smatch m;
	REQUIRE(std::regex_search(info, m, std::regex(R"(Overall number of objects\s*:\s*(\d+))")));
	CHECK(std::stoi(m[1]) == 47);
	CHECK(std::regex_search(info, std::regex(R"(All sensor labels\s*:\s*CAMERA, GPS, LIDAR, ODOMETRY)")));
	REQUIRE(std::regex_search(info, m, std::regex(R"(CAMERA\s*/\s*(\d+)\s*/)")));
	CHECK(std::stoi(m[1]) == 2);
	for (const char* label : {"GPS", "LIDAR", "ODOMETRY"})
	{
		INFO(label);
		REQUIRE(std::regex_search(info, m, std::regex(std::string(label) + R"(\s*/\s*(\d+)\s*/)")));
		CHECK(std::stoi(m[1]) == 15);
	}
	CHECK(std::regex_search(info, std::regex(R"(Observations format\s*:\s*Yes)")));
}
