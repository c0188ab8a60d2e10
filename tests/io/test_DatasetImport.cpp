#include <catch2/catch.hpp>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/TPixelLabelInfo.h>

#include <map>

#include "tests/support/RawlogContents.h"
#include "SyntheticDataset.h"
#include "libspf/core/Error.h"
#include "libspf/io/DatasetImporter.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/obs/GpsFix.h"
#include "tests/support/Autocorrelation.h"
#include "tests/support/TempPath.h"

using namespace spf::test;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::obs::CObservation3DRangeScan;
using mrpt::obs::CObservationGPS;
using mrpt::obs::CObservationOdometry;

namespace
{
double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

spf::ImportOptions optionsFor(const SyntheticDataset& d, const std::string& out)
{
	spf::ImportOptions o;
	o.datasetDir = d.dir;
	o.rawlogPath = d.dir + "/" + out;
	o.origin = testOrigin();
	o.originSource = "test";
	return o;
}

std::map<std::string, std::vector<mrpt::obs::CObservation::Ptr>> byLabel(const std::string& rawlog)
{
	std::map<std::string, std::vector<mrpt::obs::CObservation::Ptr>> m;
	for (auto& o : readRawlogObservations(rawlog)) m[o->sensorLabel].push_back(o);
	return m;
}
}  // namespace

TEST_CASE("Import: every frame gives a LIDAR, ODOMETRY and GPS observation", "[io]")
{
	auto d = lShapedDataset("basic");
	d.write();
	auto opts = optionsFor(d, "run.rawlog");
	opts.lidarPose = mrpt::poses::CPose3D(0.3, -0.1, 0.4, 0, 0, 0);
	const auto s = spf::importDataset(opts);
	const std::size_t n = d.frames.size();
	CHECK(s.written == n);
	CHECK(s.scans == n);
	CHECK(s.gpsFixes == n);
	CHECK(s.cameraFrames == 0);
	CHECK(s.skipped.empty());
	CHECK(s.imageNote.find("all " + std::to_string(n) + " frames are absent") != std::string::npos);

	// A gzip stream (magic 1f 8b), read back with MRPT's own CRawlog reader.
	const auto bytes = slurp(opts.rawlogPath);
	REQUIRE(bytes.size() > 2);
	CHECK(static_cast<unsigned char>(bytes[0]) == 0x1f);
	CHECK(static_cast<unsigned char>(bytes[1]) == 0x8b);
	const auto obs = readRawlogObservations(opts.rawlogPath);
	REQUIRE(obs.size() == 3 * n);
	for (std::size_t k = 0; k < n; ++k)
	{
		const auto& f = d.frames[k];
		const double t = spf::kSyntheticEpoch + double(f.index) / 3.4;
		// The three observations of a frame, in order, with the frame's timestamp.
		for (std::size_t j = 0; j < 3; ++j)
			CHECK(mrpt::Clock::toDouble(obs[3 * k + j]->timestamp) == Approx(t).epsilon(1e-15).margin(2e-7));

		auto scan = std::dynamic_pointer_cast<CObservation2DRangeScan>(obs[3 * k]);
		REQUIRE(scan);
		CHECK(scan->sensorLabel == "LIDAR");
		auto odo = std::dynamic_pointer_cast<CObservationOdometry>(obs[3 * k + 1]);
		REQUIRE(odo);
		CHECK(odo->sensorLabel == "ODOMETRY");
		CHECK(odo->odometry.x() == Approx(f.odomX).margin(1e-8));
		CHECK(odo->odometry.y() == Approx(f.odomY).margin(1e-8));
		CHECK(angleDiff(odo->odometry.phi(), f.odomYaw) < 1e-9);
		auto gps = std::dynamic_pointer_cast<CObservationGPS>(obs[3 * k + 2]);
		REQUIRE(gps);
		CHECK(gps->sensorLabel == "GPS");
		const auto fix = spf::readGpsFix(*gps, 10.0);
		REQUIRE(fix);
		// No noise: the fix is the RTK position (to well below a millimetre).
		const auto enu = testOrigin().toLocal(fix->position);
		CHECK(enu.x == Approx(f.x).margin(1e-4));
		CHECK(enu.y == Approx(f.y).margin(1e-4));
		CHECK(fix->sigma_m == Approx(0.05));
		CHECK(fix->fixQuality == 4);
	}

	// The scan: real angles, range limits, invalid beams, the extrinsic.
	auto scan = std::dynamic_pointer_cast<CObservation2DRangeScan>(obs[0]);
	REQUIRE(scan->getScanSize() == kBeams);
	CHECK(scan->rightToLeft);
	CHECK(scan->maxRange == Approx(50.0f));
	CHECK(scan->aperture == Approx((kBeams - 1) * kAngleInc).epsilon(1e-6));
	CHECK(scan->sensorPose.x() == Approx(0.3));
	CHECK(scan->sensorPose.y() == Approx(-0.1));
	CHECK(scan->sensorPose.z() == Approx(0.4));
	for (std::size_t i : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(541), std::size_t(1082)})
	{
		INFO("beam " << i);
		// Beam direction in the robot frame = angle_min + i * increment.
		CHECK(angleDiff(scan->sensorPose.yaw() + scan->getScanAngle(i), kAngleMin + double(i) * kAngleInc) < 1e-5);
		const double r = syntheticRange(i);
		const bool valid = std::isfinite(r) && r <= 50.0 && r >= 0.3;
		CHECK(scan->getScanRangeValidity(i) == valid);
		if (valid) CHECK(scan->getScanRange(i) == Approx(r));
	}
	std::size_t invalid = 0;
	for (std::size_t i = 0; i < kBeams; ++i) invalid += !scan->getScanRangeValidity(i);
	CHECK(invalid == 109 + 1);	// every 10th beam (0..1080) is a no-return, plus beam 7 (NaN)
	CHECK(s.nonFiniteBeams == n);
}

TEST_CASE("Import: timestamps from a timestamp column and from --rate", "[io]")
{
	auto d = lShapedDataset("timestamps", 5, 2, 5);
	d.timestampColumn = true;
	d.write();
	auto opts = optionsFor(d, "ts.rawlog");
	opts.gtTumPath = d.dir + "/gt.tum";
	const auto s = spf::importDataset(opts);
	CHECK(s.timestampSource.find("column 'timestamp'") != std::string::npos);
	const auto obs = readRawlogObservations(opts.rawlogPath);
	REQUIRE(obs.size() == 3 * d.frames.size());
	for (std::size_t k = 0; k < d.frames.size(); ++k)
		CHECK(mrpt::Clock::toDouble(obs[3 * k]->timestamp) == Approx(d.frames[k].timestamp).margin(1e-6));
	const auto gt = spf::readTum(opts.gtTumPath);
	REQUIRE(gt.size() == d.frames.size());
	CHECK(gt[3].t == Approx(d.frames[3].timestamp).margin(1e-6));
	CHECK(slurp(opts.gtTumPath).find("# timestamps: data.csv column 'timestamp'") != std::string::npos);

	// Without the column, another rate: t = 1e9 + index / rate.
	d.timestampColumn = false;
	d.write();
	opts.rate = 10.0;
	const auto s2 = spf::importDataset(opts);
	CHECK(s2.timestampSource.find("synthesised") != std::string::npos);
	// Said in the summary and in the TUM file too.
	CHECK(spf::formatSummary(s2).find("timestamps: synthesised: t = 1000000000 s + index / 10.000000 Hz") !=
		  std::string::npos);
	CHECK(slurp(opts.gtTumPath).find("# timestamps: synthesised: t = 1000000000 s + index / 10.000000 Hz") !=
		  std::string::npos);
	const auto obs2 = readRawlogObservations(opts.rawlogPath);
	CHECK(mrpt::Clock::toDouble(obs2[0]->timestamp) == Approx(1.0e9 + 10.0).margin(1e-6));
	CHECK(mrpt::Clock::toDouble(obs2.back()->timestamp) ==
		  Approx(1.0e9 + double(d.frames.back().index) / 10.0).margin(1e-6));

	// A timestamp column that goes backwards is an error naming the line.
	d.timestampColumn = true;
	d.frames[4].timestamp = d.frames[3].timestamp - 1;
	d.write();
	CHECK_THROWS_WITH(spf::importDataset(opts), Catch::Contains("data.csv:6: timestamp not increasing"));
}

TEST_CASE("Import: ground truth TUM in the map frame with the heading of the track", "[io]")
{
	auto d = lShapedDataset("gt");
	d.write();
	auto opts = optionsFor(d, "gt.rawlog");
	opts.gtTumPath = d.dir + "/gt.tum";
	const auto s = spf::importDataset(opts);
	CHECK(s.gtPoses == d.frames.size());
	const auto gt = spf::readTum(opts.gtTumPath);
	REQUIRE(gt.size() == d.frames.size());
	for (std::size_t k = 0; k < gt.size(); ++k)
	{
		INFO("frame " << k);
		CHECK(gt[k].x == Approx(d.frames[k].x).margin(1e-4));
		CHECK(gt[k].y == Approx(d.frames[k].y).margin(1e-4));
		CHECK(gt[k].z == 0.0);
		// East, standing (held east; the last standing frame may already point north), north.
		if (k < 12 + 19) CHECK(angleDiff(gt[k].yaw(), 0.0) < 0.02);
		if (k >= 12 + 20) CHECK(angleDiff(gt[k].yaw(), M_PI / 2) < 0.02);
	}
	// Exact TUM layout: 8 single-space-separated columns, no trailing space.
	std::ifstream in(opts.gtTumPath);
	std::size_t poses = 0;
	for (std::string line; std::getline(in, line);)
	{
		if (line[0] == '#') continue;
		++poses;
		CHECK(std::count(line.begin(), line.end(), ' ') == 7);
		CHECK(line.find("  ") == std::string::npos);
		CHECK(line.back() != ' ');
	}
	CHECK(poses == d.frames.size());

	// Ground truth needs the map frame.
	opts.origin.reset();
	CHECK_THROWS_WITH(spf::importDataset(opts), Catch::Contains("--origin"));
}

TEST_CASE("Import: degraded GPS has the model's statistics and stated sigma", "[io]")
{
	// 2000 frames sharing one LiDAR file, driving east at 0.5 m/s.
	SyntheticDataset d;
	d.dir = spf::test::scratchPath("synthetic/noise");
	d.sharedLidar = true;
	for (int i = 0; i < 2000; ++i) d.frames.push_back({i, 0.15 * i, 1.0, 0.15 * i, 0, 0});
	d.write();
	auto opts = optionsFor(d, "noise.rawlog");
	opts.gtTumPath = d.dir + "/gt.tum";
	opts.noisyGpsTumPath = d.dir + "/ngps.tum";
	opts.gpsNoise = spf::parseGpsNoiseSpec("iid:2.0");
	opts.seed = 5;
	const auto s = spf::importDataset(opts);
	// The median radius of 2000 fixes has a standard error of ~0.03 m.
	CHECK(s.noiseMedianRadius == Approx(2.0).margin(0.1));
	const auto gt = spf::readTum(opts.gtTumPath);
	const auto noisy = spf::readTum(opts.noisyGpsTumPath);
	REQUIRE(noisy.size() == gt.size());
	std::vector<double> r;
	for (std::size_t k = 0; k < gt.size(); ++k)
	{
		CHECK(noisy[k].t == gt[k].t);
		r.push_back(std::hypot(noisy[k].x - gt[k].x, noisy[k].y - gt[k].y));
	}
	std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
	CHECK(r[r.size() / 2] == Approx(s.noiseMedianRadius).margin(1e-3));

	// The fix in the rawlog is the noisy TUM position and states sigma = CEP / 1.1774.
	const auto obs = byLabel(opts.rawlogPath);
	REQUIRE(obs.at("GPS").size() == gt.size());
	for (std::size_t k = 0; k < gt.size(); k += 97)
	{
		const auto fix = spf::readGpsFix(*std::dynamic_pointer_cast<CObservationGPS>(obs.at("GPS")[k]), 10.0);
		REQUIRE(fix);
		CHECK(fix->sigma_m == Approx(2.0 / 1.1774).epsilon(1e-3));
		CHECK(fix->fixQuality == 1);
		const auto enu = testOrigin().toLocal(fix->position);
		CHECK(enu.x == Approx(noisy[k].x).margin(1e-5));
		CHECK(enu.y == Approx(noisy[k].y).margin(1e-5));
	}

	// gm: stated sigma sqrt(white^2 + bias^2) unless overridden (300 frames are enough).
	opts.endIndex = 300;
	opts.gpsNoise = spf::parseGpsNoiseSpec("gm");
	const auto sg = spf::importDataset(opts);
	CHECK(sg.statedSigma == Approx(std::sqrt(2.0)));
	opts.gpsNoise = spf::parseGpsNoiseSpec("gm:stated=3");
	const auto sg3 = spf::importDataset(opts);
	const auto fix3 = spf::readGpsFix(*std::dynamic_pointer_cast<CObservationGPS>(byLabel(opts.rawlogPath).at("GPS")[0]), 10.0);
	CHECK(fix3->sigma_m == Approx(3.0));
	CHECK(sg3.noiseRmsEast > 0.8);

	// The bias runs on the frame timestamps: at --rate 0.1 (10 s a frame) and tau = 30 s, fixes
	// 3 frames apart correlate by e^-1 (by e^-0.1 if frame counts were taken for seconds).
	// Bias only (white and outliers off), 2000 frames: standard error of r(3) ~0.03.
	opts.endIndex.reset();
	opts.rate = 0.1;
	opts.gpsNoise = spf::parseGpsNoiseSpec("gm:white=0,outlier_rate=0");
	spf::importDataset(opts);
	const auto gtSlow = spf::readTum(opts.gtTumPath), noisySlow = spf::readTum(opts.noisyGpsTumPath);
	REQUIRE(noisySlow.size() == 2000);
	std::vector<double> biasEast, biasNorth;
	for (std::size_t k = 0; k < gtSlow.size(); ++k)
	{
		biasEast.push_back(noisySlow[k].x - gtSlow[k].x);
		biasNorth.push_back(noisySlow[k].y - gtSlow[k].y);
	}
	CHECK(autocorrelation(biasEast, 3) == Approx(std::exp(-1.0)).margin(0.1));
	CHECK(autocorrelation(biasNorth, 3) == Approx(std::exp(-1.0)).margin(0.1));
	CHECK(autocorrelation(biasEast, 1) == Approx(std::exp(-1.0 / 3.0)).margin(0.1));
}

TEST_CASE("Import: byte-identical output for one seed, different for another", "[io]")
{
	auto d = lShapedDataset("determinism");
	d.write();
	auto opts = optionsFor(d, "a.rawlog");
	opts.gpsNoise = spf::parseGpsNoiseSpec("gm");
	opts.seed = 11;
	opts.noisyGpsTumPath = d.dir + "/a.tum";
	spf::importDataset(opts);
	opts.rawlogPath = d.dir + "/b.rawlog";
	opts.noisyGpsTumPath = d.dir + "/b.tum";
	spf::importDataset(opts);
	opts.seed = 12;
	opts.rawlogPath = d.dir + "/c.rawlog";
	opts.noisyGpsTumPath = d.dir + "/c.tum";
	spf::importDataset(opts);
	const auto a = slurp(d.dir + "/a.rawlog"), b = slurp(d.dir + "/b.rawlog"), c = slurp(d.dir + "/c.rawlog");
	CHECK(a.size() > 1000);
	CHECK(a == b);
	CHECK(a != c);
	CHECK(slurp(d.dir + "/a.tum") == slurp(d.dir + "/b.tum"));
	CHECK(slurp(d.dir + "/a.tum") != slurp(d.dir + "/c.tum"));
}

TEST_CASE("Import: --every and --frames select frames by index", "[io]")
{
	auto d = lShapedDataset("select");
	d.write();
	auto opts = optionsFor(d, "sel.rawlog");
	opts.gtTumPath = d.dir + "/sel.tum";
	opts.firstIndex = 105;
	opts.endIndex = 125;
	opts.every = 3;
	const auto s = spf::importDataset(opts);
	CHECK(s.written == 7);	// 105, 108, ..., 123
	const auto gt = spf::readTum(opts.gtTumPath);
	REQUIRE(gt.size() == 7);
	CHECK(gt.front().t == Approx(1.0e9 + 105 / 3.4).margin(1e-6));
	CHECK(gt.back().t == Approx(1.0e9 + 123 / 3.4).margin(1e-6));
	CHECK(byLabel(opts.rawlogPath).at("LIDAR").size() == 7);
	opts.firstIndex = 5000;
	opts.endIndex.reset();
	CHECK_THROWS_WITH(spf::importDataset(opts), Catch::Contains("select no frame"));
}

TEST_CASE("Import: RGB-D frames with intrinsics and instance masks", "[io]")
{
	auto d = lShapedDataset("rgbd", 3, 0, 1);
	d.write();
	fs::create_directories(d.dir + "/rgb");
	fs::create_directories(d.dir + "/depth");
	fs::create_directories(d.dir + "/masks");
	// Frame 100: depth + colour + mask; frame 101: depth only; others: nothing.
	cv::Mat depth(480, 848, CV_16UC1);
	for (int r = 0; r < depth.rows; ++r)
		for (int c = 0; c < depth.cols; ++c) depth.at<uint16_t>(r, c) = static_cast<uint16_t>(500 + r + c);
	cv::Mat color(720, 1280, CV_8UC3, cv::Scalar(10, 20, 30));
	cv::Mat mask(480, 848, CV_8UC1, cv::Scalar(0));
	mask(cv::Rect(100, 200, 20, 50)).setTo(3);
	mask(cv::Rect(400, 100, 10, 10)).setTo(7);
	REQUIRE(cv::imwrite(d.dir + "/depth/depth_00100.png", depth));
	REQUIRE(cv::imwrite(d.dir + "/rgb/rgb_00100.png", color));
	REQUIRE(cv::imwrite(d.dir + "/masks/mask_00100.png", mask));
	std::ofstream(d.dir + "/masks/mask_00100.csv") << "instance,class\n3,trunk\n7,pole\n";
	REQUIRE(cv::imwrite(d.dir + "/depth/depth_00101.png", depth));

	auto opts = optionsFor(d, "rgbd.rawlog");
	const auto s = spf::importDataset(opts);
	CHECK(s.cameraFrames == 2);
	CHECK(s.colorImages == 1);
	CHECK(s.masks == 1);
	CHECK(s.imageNote.find("2 of 4 frames have no depth image") != std::string::npos);

	const auto obs = byLabel(opts.rawlogPath);
	REQUIRE(obs.at("CAMERA").size() == 2);
	auto cam = std::dynamic_pointer_cast<CObservation3DRangeScan>(obs.at("CAMERA")[0]);
	REQUIRE(cam);
	CHECK(mrpt::Clock::toDouble(cam->timestamp) == Approx(1.0e9 + 100 / 3.4).margin(1e-6));
	REQUIRE(cam->hasRangeImage);
	CHECK(cam->range_is_depth);
	CHECK(cam->rangeUnits == Approx(0.001f));
	CHECK(cam->rangeImage.rows() == 480);
	CHECK(cam->rangeImage.cols() == 848);
	CHECK(cam->rangeImage(10, 20) == 530);
	CHECK(cam->cameraParams.fx() == 419.92);
	CHECK(cam->cameraParams.cx() == 426.27);
	CHECK(cam->cameraParams.cy() == 241.27);
	CHECK(cam->cameraParamsIntensity.ncols == 1280u);
	REQUIRE(cam->hasIntensityImage);
	CHECK(cam->intensityImage.getWidth() == 1280u);
	CHECK(cam->intensityImage.getHeight() == 720u);
	REQUIRE(cam->hasPixelLabels());
	auto labels = std::dynamic_pointer_cast<mrpt::obs::TPixelLabelInfo<1>>(cam->pixelLabels);  // 2 instances: 1 byte
	REQUIRE(labels);
	CHECK(labels->getLabelName(0) == "trunk/3");
	CHECK(labels->getLabelName(1) == "pole/7");
	CHECK(labels->checkLabel(210, 105, 0));
	CHECK_FALSE(labels->checkLabel(210, 105, 1));
	CHECK(labels->checkLabel(105, 405, 1));
	CHECK_FALSE(labels->checkLabel(0, 0, 0));

	auto depthOnly = std::dynamic_pointer_cast<CObservation3DRangeScan>(obs.at("CAMERA")[1]);
	CHECK_FALSE(depthOnly->hasIntensityImage);
	CHECK_FALSE(depthOnly->hasPixelLabels());

	// A depth image of the wrong size for the camera is a bad image (strict: error).
	REQUIRE(cv::imwrite(d.dir + "/depth/depth_00101.png", cv::Mat(100, 100, CV_16UC1, cv::Scalar(1))));
	CHECK_THROWS_WITH(spf::importDataset(opts), Catch::Contains("depth_00101.png") && Catch::Contains("848x480"));
}
