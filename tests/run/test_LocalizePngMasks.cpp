// The camera front end with its masks as PNG files (frontend.masks.source: png) against the
// same masks read from the rawlog: each frame must find its own file, and frames whose file
// is missing are counted.

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "SimulatedScenario.h"
#include "libspf/frontend/RawlogMaskSource.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/run/LocalizationRun.h"

using namespace spf::test;
namespace fs = std::filesystem;

namespace
{
// The rawlog's instance masks as <frame position, 5 digits>.png (instance i of a frame = id
// i + 1, in the order the rawlog source gives them) with <...>.csv class tables; the number of
// camera frames written.
std::size_t writeMaskPngs(const std::string& rawlog, const std::string& dir)
{
	fs::create_directories(dir);
	spf::RawlogFrameReader reader(rawlog);
	spf::RawlogFrame f;
	std::size_t position = 0, written = 0;
	for (; reader.next(f); ++position)
	{
		if (!f.camera) continue;
		const auto set = spf::frontend::masksFromPixelLabels(*f.camera, spf::frontend::MaskImageSpace::Depth);
		cv::Mat1w ids(int(f.camera->rangeImage.rows()), int(f.camera->rangeImage.cols()), ushort(0));
		char key[16];
		std::snprintf(key, sizeof(key), "%05zu", position);
		std::ofstream table(dir + "/" + key + ".csv");
		table << "id,class\n";
		for (std::size_t i = 0; i < set.masks.size(); ++i)
		{
			ids.setTo(ushort(i + 1), set.masks[i].mask);
			table << i + 1 << "," << spf::className(set.masks[i].cls) << "\n";
		}
		REQUIRE(cv::imwrite(dir + "/" + key + ".png", ids));
		++written;
	}
	return written;
}

// cfg/camera.yaml with its masks from the PNG folder instead of the rawlog.
std::string pngConfig(const std::string& maskDir, const std::string& path)
{
	YAML::Node cfg = YAML::LoadFile(sourcePath("cfg/camera.yaml"));
	REQUIRE(cfg["frontend"]["masks"]["source"].as<std::string>() == "rawlog");
	YAML::Node masks;
	masks["source"] = "png";
	masks["directory"] = maskDir;
	masks["space"] = "depth";
	cfg["frontend"]["masks"] = masks;
	YAML::Emitter out;
	out << cfg;
	writeFile(path, out.c_str());
	return path;
}

spf::LocalizationRunResult localizeSmoothed(const SimulatedScenario& s, const std::string& config)
{
	spf::LocalizationRunSetup setup;
	setup.mapPath = s.map;
	setup.rawlogPath = s.rawlog;
	setup.configPath = config;
	setup.seed = 1;
	setup.smooth = true;
	return spf::runLocalization(setup);
}

void requireSamePoses(const std::vector<spf::TumPose>& a, const std::vector<spf::TumPose>& b)
{
	REQUIRE(a.size() == b.size());
	for (std::size_t k = 0; k < a.size(); ++k)
	{
		INFO("pose " << k << " of " << a.size() << ", t = " << a[k].t);
		REQUIRE(a[k].t == b[k].t);
		REQUIRE(a[k].x == b[k].x);
		REQUIRE(a[k].y == b[k].y);
		REQUIRE(a[k].yaw() == b[k].yaw());
	}
}
}  // namespace

TEST_CASE("localize with mask PNGs: filtered and smoothed as with the rawlog's masks", "[localization]")
{
	const auto& s = smallScenario(1);
	const std::string dir = scratchDir("png-masks");
	const std::size_t cameraFrames = writeMaskPngs(s.rawlog, dir + "/masks");
	REQUIRE(cameraFrames > 10);
	const std::string config = pngConfig(dir + "/masks", dir + "/camera_png.yaml");

	const auto rawlogMasks = localizeSmoothed(s, sourcePath("cfg/camera.yaml"));
	const auto pngMasks = localizeSmoothed(s, config);
	CHECK(pngMasks.cameraFrames == cameraFrames);
	CHECK(pngMasks.framesWithoutMasks == 0);
	requireSamePoses(pngMasks.trajectory, rawlogMasks.trajectory);
	requireSamePoses(pngMasks.smoothedTrajectory, rawlogMasks.smoothedTrajectory);

	// A camera frame without its file: counted once.
	std::string last;
	for (const auto& e : fs::directory_iterator(dir + "/masks"))
		if (e.path().extension() == ".png" && e.path().string() > last) last = e.path().string();
	fs::remove(last);
	const auto missing = localizeSmoothed(s, config);
	CHECK(missing.framesWithoutMasks == 1);
}
