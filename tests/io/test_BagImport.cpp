// `spf import BAG`: ROS 1 and ROS 2 bags, written by rosbags' own writers from a simulated
// recording (tools/rosbag/spf_bag.py from-dataset), import to the simulator's observations.

#include <catch2/catch.hpp>

#include <mrpt/obs/CObservationGPS.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/BagConverter.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/obs/GpsFix.h"
#include "tests/sim/SimTestRun.h"
#include "tests/support/SameObservations.h"
#include "tests/support/TempPath.h"

namespace fs = std::filesystem;
using spf::sim::test::readFile;
using spf::sim::test::readRawlog;

namespace
{
const std::string kPython = std::string(SPF_SOURCE_DIR) + "/.venv/bin/python3";
const std::string kTool = std::string(SPF_SOURCE_DIR) + "/tools/rosbag/spf_bag.py";

// A short simulated recording with every sensor (cfg/sim/small.yaml cut to 8 s) and its dataset folder.
struct Recording
{
	fs::path out, dataset;
	std::string lidarPose, origin;	// as IMPORT.txt gives them
};

const Recording& recording()
{
	static const Recording r = [] {
		std::string yaml = readFile(std::string(SPF_SOURCE_DIR) + "/cfg/sim/small.yaml");
		yaml = std::regex_replace(yaml, std::regex("max_duration: \\d+"), "max_duration: 8");
		yaml = std::regex_replace(yaml, std::regex("layout: layout-small.yaml\n"), "");
		yaml = spf::sim::test::layoutLine("layout-small.yaml") + yaml;
		Recording rec;
		rec.out = spf::sim::test::simulate("bag", spf::sim::test::writeScenario("bag", yaml), 5, "--dataset");
		rec.dataset = rec.out / "dataset";
		const std::string cmd = readFile(rec.dataset / "IMPORT.txt");
		std::smatch m;
		REQUIRE(std::regex_search(cmd, m, std::regex("--lidar-pose (\\S+)")));
		rec.lidarPose = m[1];
		REQUIRE(std::regex_search(cmd, m, std::regex("--origin (\\S+)")));
		rec.origin = m[1];
		return rec;
	}();
	return r;
}

struct Run
{
	int exitCode;
	std::string output;
};

Run run(const std::string& cmd)
{
	const fs::path log = spf::test::scratchDir() / "bag-cmd.log";
	const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
	return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readFile(log)};
}

Run cli(const std::string& args) { return run(std::string(SPF_CLI) + " " + args); }

// Writes the recording as a bag with rosbags' writer (format ros1, ros2 or ros2-mcap).
fs::path writeBag(const std::string& name, const std::string& format, const std::string& extra = "")
{
	const Recording& rec = recording();
	const fs::path bag = spf::test::scratchDir() / name;
	fs::remove_all(bag);
	const auto r = run(kPython + " " + kTool + " from-dataset " + rec.dataset.string() + " " + bag.string() +
					   " --format " + format + " --lidar-pose " + rec.lidarPose + " --camera " +
					   (rec.dataset / "camera.yaml").string() + " " + extra);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	return bag;
}

std::vector<spf::GpsFix> gpsFixes(const std::string& rawlog)
{
	std::vector<spf::GpsFix> out;
	for (const auto& o : readRawlog(rawlog))
		if (const auto* g = dynamic_cast<const mrpt::obs::CObservationGPS*>(o.get()))
			if (auto f = spf::readGpsFix(*g, 1.0)) out.push_back(*f);
	return out;
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }
}  // namespace

TEST_CASE("spf import BAG: ROS 1, ROS 2 (sqlite3) and ROS 2 (mcap) bags of a simulated recording", "[io][bag]")
{
	REQUIRE(fs::exists(kPython));  // scripts/setup.sh creates the environment
	const Recording& rec = recording();
	auto sim = spf::test::byLabel(readRawlog((rec.out / "run.rawlog").string()));
	REQUIRE(sim["CAMERA"].size() >= 5);
	const auto simGt = spf::readTum((rec.out / "ground_truth.tum").string());

	// The folder import with the same GPS degradation: the reference for the GPS the filter gets.
	const fs::path dir = spf::test::scratchDir();
	const std::string common = " --origin " + rec.origin + " --gps-noise gm --seed 3";
	const auto folder = cli(
		"import " + rec.dataset.string() + " -o " + (dir / "folder.rawlog").string() + " --lidar-pose " +
		rec.lidarPose + " --camera " + (rec.dataset / "camera.yaml").string() + common);
	INFO(folder.output);
	REQUIRE(folder.exitCode == 0);
	const auto folderGps = gpsFixes((dir / "folder.rawlog").string());

	for (const std::string format : {"ros1", "ros2", "ros2-mcap"})
	{
		INFO("format " << format);
		const fs::path bag = writeBag(format == "ros1" ? "run.bag" : "run-" + format, format);
		const std::string rawlog = (dir / (format + ".rawlog")).string(), gt = (dir / (format + "_gt.tum")).string();
		// No --lidar-pose, no --camera: the mounts come from the bag's TF and CameraInfo.
		const auto r = cli("import " + bag.string() + " -o " + rawlog + " --gt " + gt + common);
		INFO(r.output);
		REQUIRE(r.exitCode == 0);
		CHECK(has(r.output, "bag topics: lidar /scan, odometry /odom, rtk /gps/filtered, gps -, depth "
							"/camera/depth/image_rect_raw, colour -, mask /camera/instance_mask"));
		CHECK(has(r.output, "LiDAR frame laser from TF, camera from CameraInfo + TF"));
		CHECK(has(r.output, "the only fix topic /gps/filtered is RTK: it is the ground truth"));
		CHECK(has(r.output, "odometry heading offset: 0.0 deg applied (auto:"));
		CHECK_FALSE(fs::exists(rawlog + ".bag.d"));	 // the converted folder is removed

		// Exactly the simulator's observations (its GPS is not in this bag: compared below).
		auto imp = spf::test::byLabel(readRawlog(rawlog));
		spf::test::checkSameSensorObservations(sim, imp, {false, true});

		// The RTK topic is the ground truth, and the filter's GPS is degraded from it exactly as
		// the folder import degrades the folder's RTK columns.
		const auto igt = spf::readTum(gt);
		REQUIRE(igt.size() == simGt.size());
		for (std::size_t i = 0; i < igt.size(); ++i)
		{
			CHECK(std::abs(simGt[i].t - igt[i].t) < 2e-6);
			CHECK(std::hypot(simGt[i].x - igt[i].x, simGt[i].y - igt[i].y) < 1e-3);
		}
		const auto gps = gpsFixes(rawlog);
		REQUIRE(gps.size() == folderGps.size());
		for (std::size_t i = 0; i < gps.size(); ++i)
		{
			CHECK(gps[i].position.lat_deg == folderGps[i].position.lat_deg);
			CHECK(gps[i].position.lon_deg == folderGps[i].position.lon_deg);
			CHECK(gps[i].position.height_m == folderGps[i].position.height_m);
			CHECK(gps[i].sigma_m == folderGps[i].sigma_m);
			CHECK(gps[i].fixQuality == folderGps[i].fixQuality);
		}
	}
}

TEST_CASE("spf import BAG: a bag carrying the simulator's GPS imports to the simulator's rawlog, bit for bit", "[io][bag]")
{
	// The simulator's degraded GPS (the dataset's noisy_gps.csv) as a second receiver /fix:
	// every observation of the import equals the simulator's own, GPS included, compared with ==
	// (the LaserScan's angle increment is a float32: the unused beam aperture to float32).
	const Recording& rec = recording();
	auto sim = spf::test::byLabel(readRawlog((rec.out / "run.rawlog").string()));
	REQUIRE(sim["GPS"].size() == sim["LIDAR"].size());
	for (const std::string format : {"ros1", "ros2-mcap"})
	{
		INFO("format " << format);
		const fs::path bag = writeBag(format == "ros1" ? "sim-gps.bag" : "sim-gps-" + format, format, "--gps-fixes " + (rec.dataset / "noisy_gps.csv").string());
		const std::string rawlog = (spf::test::scratchDir() / ("sim-gps-" + format + ".rawlog")).string();
		const auto r = cli("import " + bag.string() + " -o " + rawlog);
		INFO(r.output);
		REQUIRE(r.exitCode == 0);
		CHECK(has(r.output, "ground truth from /gps/filtered, the filter gets the recorded fixes of /fix"));
		auto imp = spf::test::byLabel(readRawlog(rawlog));
		spf::test::checkSameSensorObservations(sim, imp, {true, true});
	}
}

TEST_CASE("spf import BAG: a second, plain GPS topic is given to the filter with its covariance", "[io][bag]")
{
	const Recording& rec = recording();
	const fs::path bag = writeBag("two-fixes", "ros2", "--gps-offset 1.5,-0.5 --gps-sigma 2.5 --omit camera");
	const fs::path dir = spf::test::scratchDir();
	const std::string rawlog = (dir / "two-fixes.rawlog").string(), gt = (dir / "two-fixes_gt.tum").string();
	const auto r = cli("import " + bag.string() + " -o " + rawlog + " --gt " + gt + " --origin " + rec.origin);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	CHECK(has(r.output, "ground truth from /gps/filtered, the filter gets the recorded fixes of /fix"));
	CHECK(has(r.output, "median stated sigma 2.500 m"));
	const auto truth = spf::readTum(gt);
	const auto gps = gpsFixes(rawlog);
	REQUIRE(gps.size() == truth.size());
	REQUIRE(gps.size() > 20);
	const spf::GeoOrigin origin = [&] {
		std::vector<double> v;
		std::stringstream ss(rec.origin);
		for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stod(item));
		return spf::GeoOrigin(v[0], v[1], v[2]);
	}();
	for (std::size_t i = 0; i < gps.size(); ++i)
	{
		const auto p = origin.toLocal(gps[i].position);
		CHECK(p.x - truth[i].x == Approx(1.5).margin(0.01));
		CHECK(p.y - truth[i].y == Approx(-0.5).margin(0.01));
		CHECK(gps[i].sigma_m == Approx(2.5));
		CHECK(gps[i].fixQuality == 1);
	}
	// A recorded GPS is not degraded again.
	const auto noisy = cli("import " + bag.string() + " -o " + rawlog + " --gps-noise gm");
	CHECK(noisy.exitCode == 1);
	CHECK(has(noisy.output, "carries recorded GPS fixes"));
}

TEST_CASE("spf import BAG: bad bags and topics give clear errors", "[io][bag]")
{
	const fs::path dir = spf::test::scratchDir();
	const std::string out = " -o " + (dir / "bad.rawlog").string();
	const fs::path good = writeBag("good.bag", "ros1", "--omit camera");

	// Truncated: the second half of the file is missing.
	const fs::path cut = dir / "truncated.bag";
	{
		const std::string bytes = readFile(good);
		std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
	}
	auto r = cli("import " + cut.string() + out);
	INFO(r.output);
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "error: " + cut.string() + ": cannot read the bag"));
	CHECK_FALSE(fs::exists(dir / "bad.rawlog"));

	// Not a bag at all.
	const fs::path junk = dir / "junk.mcap";
	std::ofstream(junk) << "not a bag\n";
	r = cli("import " + junk.string() + out);
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "error: " + junk.string() + ": cannot read the bag"));

	// Missing topics.
	const fs::path noOdom = writeBag("no-odom.bag", "ros1", "--omit odom,camera");
	r = cli("import " + noOdom.string() + out);
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "no Odometry topic (nav_msgs/msg/Odometry) in the bag (topics: /gps/filtered"));
	const fs::path noFix = writeBag("no-fix", "ros2-mcap", "--omit gps,camera");
	r = cli("import " + noFix.string() + out);
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "no NavSatFix topic in the bag"));

	// Wrong types and unknown topics.
	r = cli("import " + good.string() + out + " --lidar-topic /odom");
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "--lidar-topic /odom: the topic is nav_msgs/msg/Odometry, expected sensor_msgs/msg/LaserScan"));
	r = cli("import " + good.string() + out + " --odom-topic /wheel_odom");
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "--odom-topic /wheel_odom: no such topic in the bag (topics: /gps/filtered (sensor_msgs/msg/NavSatFix)"));
	// Topic options on a dataset folder.
	r = cli("import " + recording().dataset.string() + out + " --lidar-topic /scan");
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "apply to ROS bags only"));
	// No RTK topic: no ground truth.
	const fs::path gpsOnly = writeBag("gps-only", "ros2", "--gps-offset 1,1 --omit gps,camera");
	r = cli("import " + gpsOnly.string() + out + " --gt " + (dir / "gt.tum").string() + " --origin " + recording().origin);
	CHECK(r.exitCode == 1);
	CHECK(has(r.output, "the bag has no RTK fix topic (/fix is a plain GPS fix), so there is no ground truth"));
	r = cli("import " + gpsOnly.string() + out);
	INFO(r.output);
	CHECK(r.exitCode == 0);
	CHECK(has(r.output, "no RTK fix topic: no ground truth; the filter gets the recorded fixes of /fix"));
}

TEST_CASE("spf import BAG: colour images (CompressedImage) become the RGB-D observation's intensity image", "[io][bag]")
{
	// The recording with a colour PNG at every depth frame, as a folder and as a ROS 2 bag.
	const Recording& rec = recording();
	const fs::path ds = spf::test::scratchDir() / "colour-dataset";
	fs::remove_all(ds);
	fs::copy(rec.dataset, ds, fs::copy_options::recursive);
	fs::create_directories(ds / "rgb");
	std::istringstream in(readFile(ds / "data.csv"));
	std::string csv, line;
	std::getline(in, line);
	csv = line + "\n";
	int images = 0;
	while (std::getline(in, line))
	{
		std::vector<std::string> f;
		std::stringstream ss(line);
		for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
		if (!f.at(3).empty())  // depth_image: give it a colour image (column rgb_image)
		{
			cv::Mat3b img(720, 1280, cv::Vec3b(0, 0, 0));
			for (int r = 0; r < img.rows; ++r)
				for (int c = 0; c < img.cols; ++c) img(r, c) = cv::Vec3b(uchar(r + images), uchar(c), uchar(r ^ c));
			f[2] = "rgb/rgb_" + f[0] + ".png";
			REQUIRE(cv::imwrite((ds / f[2]).string(), img));
			++images;
		}
		std::string joined;
		for (std::size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
		csv += joined + (line.back() == ',' ? "," : "") + "\n";
	}
	std::ofstream(ds / "data.csv") << csv;
	REQUIRE(images >= 5);
	const fs::path bag = spf::test::scratchDir() / "colour-bag";
	fs::remove_all(bag);
	auto w = run(kPython + " " + kTool + " from-dataset " + ds.string() + " " + bag.string() + " --format ros2 --lidar-pose " +
				 rec.lidarPose + " --camera " + (ds / "camera.yaml").string());
	INFO(w.output);
	REQUIRE(w.exitCode == 0);
	const fs::path dir = spf::test::scratchDir();
	const auto folder = cli("import " + ds.string() + " -o " + (dir / "colour-folder.rawlog").string() + " --lidar-pose " +
							rec.lidarPose + " --camera " + (ds / "camera.yaml").string());
	INFO(folder.output);
	REQUIRE(folder.exitCode == 0);
	const auto r = cli("import " + bag.string() + " -o " + (dir / "colour-bag.rawlog").string());
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	CHECK(has(r.output, "colour /camera/color/image_raw/compressed"));
	CHECK(has(r.output, "CAMERA " + std::to_string(images) + " with colour " + std::to_string(images)));
	auto a = spf::test::byLabel(readRawlog((dir / "colour-folder.rawlog").string()));
	auto b = spf::test::byLabel(readRawlog((dir / "colour-bag.rawlog").string()));
	spf::test::checkSameSensorObservations(a, b, {true, true});
	REQUIRE(a["CAMERA"].size() == std::size_t(images));
	for (std::size_t i = 0; i < a["CAMERA"].size(); ++i)
	{
		const auto& x = dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*a["CAMERA"][i]);
		const auto& y = dynamic_cast<const mrpt::obs::CObservation3DRangeScan&>(*b["CAMERA"][i]);
		REQUIRE(x.hasIntensityImage);
		REQUIRE(y.hasIntensityImage);
		const cv::Mat ix = x.intensityImage.asCvMatRef(), iy = y.intensityImage.asCvMatRef();
		REQUIRE(ix.size() == iy.size());
		CHECK(cv::norm(ix, iy, cv::NORM_INF) == 0);
	}
}

TEST_CASE("isRosBag: bag files and ROS 2 bag folders, not dataset folders", "[io][bag]")
{
	const fs::path dir = spf::test::scratchDir() / "isbag";
	fs::create_directories(dir / "ros2");
	fs::create_directories(dir / "folder");
	std::ofstream(dir / "ros2" / "metadata.yaml") << "rosbag2_bagfile_information: {}\n";
	std::ofstream(dir / "folder" / "data.csv") << "index\n";
	CHECK(spf::isRosBag((dir / "ros2").string()));
	CHECK_FALSE(spf::isRosBag((dir / "folder").string()));
	CHECK(spf::isRosBag("x.bag"));
	CHECK(spf::isRosBag("x.db3"));
	CHECK(spf::isRosBag("x.mcap"));
	CHECK_FALSE(spf::isRosBag("x.rawlog"));
}
