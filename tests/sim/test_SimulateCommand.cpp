#include <catch2/catch.hpp>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>

#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/obs/GpsFix.h"

#include "SimTestRun.h"
#include "tests/support/RunCli.h"
#include "tests/support/TempPath.h"

namespace fs = std::filesystem;
using namespace spf::sim::test;

namespace
{
fs::path simulateSmall(const std::string& name, int seed, const std::string& extra = "")
{
	return simulate(name, "small.yaml", seed, extra);
}
}  // namespace

TEST_CASE("spf simulate: byte-identical outputs for a seed, different for another", "[sim]")
{
	const fs::path a = simulateSmall("det-a", 7, "--dataset");
	const fs::path b = simulateSmall("det-b", 7, "--dataset");
	const fs::path c = simulateSmall("det-c", 8);
	int compared = 0;
	for (const auto& entry : fs::recursive_directory_iterator(a))
	{
		if (!entry.is_regular_file()) continue;
		const fs::path rel = fs::relative(entry.path(), a);
		INFO(rel.string());
		REQUIRE(fs::exists(b / rel));
		CHECK(readFile(entry.path()) == readFile(b / rel));
		++compared;
	}
	CHECK(compared > 100);	// rawlog, TUMs, survey, summary and the dataset files
	CHECK(readFile(a / "run.rawlog") != readFile(c / "run.rawlog"));
	// Same motion for any seed; only the frame moves with the survey noise (the ground truth is
	// in the frame of the default map of the noisy survey: its centroid, a few mm off).
	const auto ga = spf::readTum((a / "ground_truth.tum").string()), gc = spf::readTum((c / "ground_truth.tum").string());
	REQUIRE(ga.size() == gc.size());
	for (std::size_t i = 0; i < ga.size(); ++i)
	{
		CHECK(ga[i].t == gc[i].t);
		CHECK(std::hypot(ga[i].x - gc[i].x, ga[i].y - gc[i].y) < 0.01);
	}
	CHECK(readFile(a / "survey.geojson") != readFile(c / "survey.geojson"));	 // survey noise
}

TEST_CASE("spf simulate: the rawlog reads back with MRPT's reader, frame by frame", "[sim]")
{
	const fs::path out = simulateSmall("readback", 3);
	const auto obs = readRawlog((out / "run.rawlog").string());
	const auto gt = spf::readTum((out / "ground_truth.tum").string());
	REQUIRE(!gt.empty());
	std::map<std::string, int> counts;
	std::map<double, int> perStamp;
	int labelled = 0;
	for (const auto& o : obs)
	{
		counts[o->sensorLabel]++;
		REQUIRE(o->timestamp != INVALID_TIMESTAMP);
		perStamp[mrpt::Clock::toDouble(o->timestamp)]++;
		if (auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o))
		{
			CHECK(o->sensorLabel == "LIDAR");
			CHECK(scan->getScanSize() == 1083u);
		}
		else if (auto cam = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o))
		{
			CHECK(o->sensorLabel == "CAMERA");
			REQUIRE(cam->hasRangeImage);
			CHECK(cam->rangeImage.cols() == 848);
			CHECK(cam->rangeImage.rows() == 480);
			CHECK(cam->cameraParams.fx() == Approx(419.92));
			REQUIRE(cam->hasPixelLabels());
			for (const auto& [bit, name] : cam->pixelLabels->pixelLabelNames)
			{
				CHECK((name.rfind("trunk/", 0) == 0 || name.rfind("pole/", 0) == 0));
				++labelled;
			}
		}
		else if (auto gps = std::dynamic_pointer_cast<mrpt::obs::CObservationGPS>(o))
		{
			CHECK(o->sensorLabel == "GPS");
			const auto fix = spf::readGpsFix(*gps, 1.0);
			REQUIRE(fix);
			CHECK(fix->sigma_m > 0);
		}
		else
			CHECK(std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(o) != nullptr);
	}
	CHECK(counts["LIDAR"] == static_cast<int>(gt.size()));
	CHECK(counts["ODOMETRY"] == static_cast<int>(gt.size()));
	CHECK(counts["GPS"] == static_cast<int>(gt.size()));
	CHECK(counts["CAMERA"] == static_cast<int>((gt.size() + 1) / 2));  // every 2nd frame
	CHECK(labelled > 0);
	// Every observation's timestamp is a ground-truth timestamp.
	// (TUM files hold microseconds.)
	REQUIRE(perStamp.size() == gt.size());
	auto it = perStamp.begin();
	for (const auto& p : gt) CHECK(std::abs((it++)->first - p.t) < 2e-6);
}

TEST_CASE("spf simulate: the rawlog reads with the localiser's frame reader like an imported one", "[sim]")
{
	const fs::path out = simulateSmall("frames", 4);
	const auto gt = spf::readTum((out / "ground_truth.tum").string());
	spf::RawlogFrameReader reader((out / "run.rawlog").string());
	spf::RawlogFrame f;
	std::size_t i = 0, cameras = 0;
	while (reader.next(f))
	{
		REQUIRE(i < gt.size());
		CHECK(std::abs(f.stamp() - gt[i].t) < 2e-6);
		CHECK(f.scan);
		CHECK(f.odometry);
		CHECK(f.gps);
		if (f.camera)
		{
			++cameras;
			CHECK(f.camera->hasPixelLabels());
		}
		++i;
	}
	CHECK(i == gt.size());
	CHECK(cameras == (gt.size() + 1) / 2);
}

TEST_CASE("spf simulate: bad scenarios are clear errors", "[sim]")
{
	const fs::path dir = spf::test::scratchDir() / "test-sim" / "bad";
	fs::create_directories(dir);
	const std::string layout = std::string(SPF_SOURCE_DIR) + "/cfg/sim/layout-small.yaml";
	auto expectError = [&](const std::string& yaml, const std::string& needle) {
		std::ofstream(dir / "s.yaml") << yaml;
		const std::string log = (dir / "log.txt").string();
		const int rc = runCli(
			"simulate --layout " + layout + " --scenario " + (dir / "s.yaml").string() + " -o " + (dir / "out").string(), log);
		const std::string text = readFile(log);
		INFO(text);
		CHECK(rc != 0);
		CHECK(text.find(needle) != std::string::npos);
	};
	expectError("lidar: {beams: 1083, bemas: 3}\n", "unknown key 'bemas'");
	expectError("camera: {detection: {miss: 1.5}}\n", "detection probabilities");
	expectError("events: [{type: teleport, at: 3}]\n", "unknown event type 'teleport'");
	expectError("gps: {model: 'iid:abc'}\n", "gps");
	expectError("frame_rate: [1, 2]\n", "'frame_rate' must be a number");
	expectError("world: {foliage_per_m: 5\n", "invalid YAML");
}

TEST_CASE("spf simulate: the rawlog's odometry and GPS carry the configured errors against the ground truth", "[sim]")
{
	// Only a 4 % odometry scale error and 0.5 deg/m heading drift; i.i.d. GPS with a 1 m CEP.
	const std::string scenario = writeScenario(
		"errors", layoutLine("layout-small.yaml") +
			"trajectory: {corridors: all}\ncamera: {enabled: false}\n"
			"odometry: {scale_error: 0.04, slip_sigma: 0, lateral_slip_sigma: 0, "
			"heading_drift_deg_per_m: 0.5, heading_noise_deg_per_sqrt_m: 0}\n"
			"gps: {model: 'iid:1.0'}\n");
	const fs::path out = simulate("errors", scenario, 3);
	const auto gt = spf::readTum((out / "ground_truth.tum").string());
	std::vector<mrpt::poses::CPose2D> odo;
	std::vector<double> radial;
	for (const auto& o : readRawlog((out / "run.rawlog").string()))
	{
		if (auto od = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(o)) odo.push_back(od->odometry);
		else if (auto g = std::dynamic_pointer_cast<mrpt::obs::CObservationGPS>(o))
		{
			const auto fix = spf::readGpsFix(*g, 1.0);
			REQUIRE(fix);
			CHECK(fix->sigma_m == Approx(1.0 / 1.1774).epsilon(1e-3));
		}
	}
	REQUIRE(odo.size() == gt.size());
	REQUIRE(gt.size() > 200);
	// Per frame: the odometry increment is the true one (in the previous robot frame) scaled by
	// 1.04, turned by 0.5 deg per metre more.
	double trueLength = 0, odoLength = 0;
	for (std::size_t i = 1; i < gt.size(); ++i)
	{
		const mrpt::poses::CPose2D a(gt[i - 1].x, gt[i - 1].y, gt[i - 1].yaw()), b(gt[i].x, gt[i].y, gt[i].yaw());
		const mrpt::poses::CPose2D t = b - a, m = odo[i] - odo[i - 1];
		const double dist = std::hypot(t.x(), t.y());
		CHECK(m.x() == Approx(1.04 * t.x()).margin(2e-5));
		CHECK(m.y() == Approx(1.04 * t.y()).margin(2e-5));
		CHECK(m.phi() == Approx(t.phi() + 0.5 * M_PI / 180 * dist).margin(2e-5));
		trueLength += dist;
		odoLength += std::hypot(m.x(), m.y());
	}
	CHECK(odoLength / trueLength == Approx(1.04).epsilon(1e-4));
	// noisy_gps.tum holds the fixes of the rawlog; their error against the ground truth (the
	// antenna is over the base) has the configured CEP.
	const auto gps = spf::readTum((out / "noisy_gps.tum").string());
	REQUIRE(gps.size() == gt.size());
	for (std::size_t i = 0; i < gt.size(); ++i)
	{
		CHECK(gps[i].t == gt[i].t);
		radial.push_back(std::hypot(gps[i].x - gt[i].x, gps[i].y - gt[i].y));
	}
	std::nth_element(radial.begin(), radial.begin() + radial.size() / 2, radial.end());
	CHECK(radial[radial.size() / 2] == Approx(1.0).margin(0.15));
}

TEST_CASE("spf bench simulate: times a whole generation against a target", "[sim]")
{
	const std::string scenario = std::string(SPF_SOURCE_DIR) + "/cfg/sim/small.yaml";
	const auto r = spf::test::runCli("bench simulate --scenario " + scenario + " --repeats 2");
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	CHECK(r.output.find("run 2: 86 frames (43 camera)") != std::string::npos);
	CHECK(std::regex_search(r.output, std::regex(R"(simulate 'small' on layout .*layout-small.yaml: 86 frames \(43 camera frames\), best of 2: [0-9.]+ s wall)")));
	CHECK(r.output.find("target: whole generation < 30 s: met") != std::string::npos);
	// A target no run can meet fails the benchmark; bad inputs are errors.
	const auto slow = spf::test::runCli("bench simulate --scenario " + scenario + " --max-seconds 1e-9");
	CHECK(slow.exitCode != 0);
	CHECK(slow.output.find("exceeds the target") != std::string::npos);
	const auto bad = spf::test::runCli("bench simulate --scenario " + scenario + "-nope");
	CHECK(bad.exitCode != 0);
	CHECK(bad.output.find("configuration file not found") != std::string::npos);
}
