// `spf import DATASET_DIR|BAG -o RUN.rawlog ...`: dataset folder or ROS bag -> rawlog + TUM files.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "CliRange.h"
#include "CommandRegistry.h"
#include "MapInput.h"
#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"
#include "libspf/io/BagConverter.h"
#include "libspf/io/DatasetImporter.h"
#include "libspf/map/CSemanticWallMap.h"

namespace
{
std::vector<double> parseNumbers(const std::string& text, const std::string& option)
{
	std::vector<double> v;
	std::stringstream ss(text);
	std::string item;
	while (std::getline(ss, item, ','))
	{
		char* end = nullptr;
		const double d = std::strtod(item.c_str(), &end);
		if (item.empty() || *end != '\0' || !std::isfinite(d))
			throw spf::Error(option + " '" + text + "': not a finite number: '" + item + "'");
		v.push_back(d);
	}
	return v;
}

struct ImportArgs
{
	std::string dataset, output, gt, map, origin, noise = "none", noisyTum, frames, lidarPose, camera;
	std::uint64_t seed = 0;
	std::size_t every = 1;
	double rate = 3.4;
	bool skipBad = false;
	double headingWindow = 1.0;
	std::string odomYawOffset = "auto";
	spf::BagTopics topics;
	std::string baseFrame, bagDataset;
	double maxAge = 1.0;
	// Overrides of the gm model's parameters (NaN = keep).
	double white = NAN, bias = NAN, tau = NAN, outRate = NAN, outDof = NAN, outScale = NAN, stated = NAN;
};

void applyNoiseOverrides(const ImportArgs& a, spf::GpsNoiseParams& p)
{
	const bool anyGm = !std::isnan(a.white) || !std::isnan(a.bias) || !std::isnan(a.tau) ||
					   !std::isnan(a.outRate) || !std::isnan(a.outDof) || !std::isnan(a.outScale);
	if (anyGm && p.kind != spf::GpsNoiseParams::Kind::GaussMarkov)
		throw spf::Error("--gps-white-sigma/--gps-bias-*/--gps-outlier-* apply to --gps-noise gm only");
	if (!std::isnan(a.white)) p.whiteSigma = a.white;
	if (!std::isnan(a.bias)) p.biasSigma = a.bias;
	if (!std::isnan(a.tau)) p.biasTau = a.tau;
	if (!std::isnan(a.outRate)) p.outlierRate = a.outRate;
	if (!std::isnan(a.outDof)) p.outlierDof = a.outDof;
	if (!std::isnan(a.outScale)) p.outlierScale = a.outScale;
	if (!std::isnan(a.stated))
	{
		if (a.stated < 0) throw spf::Error("--gps-stated-sigma must be >= 0");
		p.statedSigma = a.stated;
	}
	spf::validate(p);
}

// Removes the converted folder of a bag unless it was asked to be kept.
struct ScratchDir
{
	std::filesystem::path path;
	bool keep = false;
	~ScratchDir()
	{
		std::error_code ec;
		if (!keep && !path.empty()) std::filesystem::remove_all(path, ec);
	}
};

/** x,y,z [m], yaw,pitch,roll [deg] */
mrpt::poses::CPose3D poseFromDegrees(const std::vector<double>& v)
{
	const double d = M_PI / 180.0;
	return mrpt::poses::CPose3D(v[0], v[1], v[2], v[3] * d, v[4] * d, v[5] * d);
}

/** Converts a ROS bag to a dataset folder (kept with --bag-dataset, else removed by `scratch`)
 * and takes its LiDAR mount and camera unless given on the command line. */
spf::BagConversion convertBagInto(const ImportArgs& a, spf::ImportOptions& o, ScratchDir& scratch)
{
	auto b = spf::defaultBagTool(SPF_SOURCE_DIR);
	b.bag = a.dataset;
	scratch.keep = !a.bagDataset.empty();
	scratch.path = scratch.keep ? std::filesystem::path(a.bagDataset) : std::filesystem::path(a.output + ".bag.d");
	if (scratch.keep && spf::pathExists(scratch.path))
		throw spf::Error("--bag-dataset " + a.bagDataset + ": exists; give a new folder for the converted bag");
	std::filesystem::remove_all(scratch.path);
	b.outDir = scratch.path.string();
	b.topics = a.topics;
	b.baseFrame = a.baseFrame;
	b.maxAge = a.maxAge;
	std::cerr << "import: converting the bag " << a.dataset << " (rosbags)\n";
	spf::BagConversion bag = spf::convertBag(b);
	o.datasetDir = b.outDir;
	if (!bag.groundTruth && !a.gt.empty())
		throw spf::Error(a.dataset + ": --gt: the bag has no RTK fix topic (" + bag.topics.gps +
						 " is a plain GPS fix), so there is no ground truth; name one with --rtk-topic");
	if (bag.lidarPose && a.lidarPose.empty()) o.lidarPose = poseFromDegrees(*bag.lidarPose);
	if (bag.cameraYaml && a.camera.empty()) o.camera = spf::loadCameraConfig(*bag.cameraYaml);
	return bag;
}

void rejectBagTopics(const ImportArgs& a)
{
	for (const auto* t : {&a.topics.lidar, &a.topics.odom, &a.topics.rtk, &a.topics.gps, &a.topics.depth,
						  &a.topics.color, &a.topics.mask, &a.topics.depthInfo, &a.topics.colorInfo})
		if (!t->empty()) throw spf::Error(a.dataset + ": the --*-topic options apply to ROS bags only");
}

/** The local frame: the map's own georeference (so that ground truth, GPS and map share one
 * frame) or --origin; neither: the importer's default. */
void setLocalFrame(const ImportArgs& a, spf::ImportOptions& o)
{
	if (!a.map.empty() && !a.origin.empty())
		throw spf::Error("give --map or --origin, not both (the map's georeference is the frame)");
	if (!a.map.empty())
	{
		o.origin = spf::CSemanticWallMap::loadFromFile(a.map)->geometry().origin;
		o.originSource = "map " + a.map;
	}
	if (!a.origin.empty())
	{
		o.origin = spf::cli::parseOrigin(a.origin);
		o.originSource = "--origin";
	}
}

/** --frames A:B, either bound may be empty. */
void setFrameRange(const std::string& frames, spf::ImportOptions& o)
{
	const auto colon = frames.find(':');
	if (colon == std::string::npos) throw spf::Error("--frames needs A:B (frame index range [A, B))");
	auto bound = [&](const std::string& s) -> std::optional<long long> {
		if (s.empty()) return std::nullopt;
		char* end = nullptr;
		const long long v = std::strtoll(s.c_str(), &end, 10);
		if (*end != '\0') throw spf::Error("--frames '" + frames + "': not an integer: '" + s + "'");
		return v;
	};
	o.firstIndex = bound(frames.substr(0, colon));
	o.endIndex = bound(frames.substr(colon + 1));
}

/** --odom-yaw-offset: auto or one angle within [-360, 360] deg. */
void setOdomYawOffset(const std::string& text, spf::ImportOptions& o)
{
	if (text == "auto")
	{
		o.odomYawAuto = true;
		return;
	}
	const auto v = parseNumbers(text, "--odom-yaw-offset");
	if (v.size() != 1) throw spf::Error("--odom-yaw-offset '" + text + "': expected auto or one angle [deg]");
	if (std::abs(v[0]) > 360) throw spf::Error("--odom-yaw-offset: " + text + " deg is outside [-360, 360]");
	o.odomYawOffset = v[0] * M_PI / 180.0;
}

void runImport(const ImportArgs& a)
{
	spf::ImportOptions o;
	o.datasetDir = a.dataset;
	std::optional<spf::BagConversion> bag;
	ScratchDir scratch;
	if (spf::isRosBag(a.dataset))
		bag = convertBagInto(a, o, scratch);
	else
		rejectBagTopics(a);
	o.rawlogPath = a.output;
	o.gtTumPath = a.gt;
	o.noisyGpsTumPath = a.noisyTum;
	setLocalFrame(a, o);
	o.gpsNoise = spf::parseGpsNoiseSpec(a.noise);
	applyNoiseOverrides(a, o.gpsNoise);
	o.seed = a.seed;
	o.rate = a.rate;
	o.every = a.every;
	if (!a.frames.empty()) setFrameRange(a.frames, o);
	if (!a.lidarPose.empty())
	{
		const auto v = parseNumbers(a.lidarPose, "--lidar-pose");
		if (v.size() != 6) throw spf::Error("--lidar-pose needs x,y,z,yaw,pitch,roll (m, degrees)");
		o.lidarPose = poseFromDegrees(v);
	}
	if (!a.camera.empty()) o.camera = spf::loadCameraConfig(a.camera);
	o.skipBad = a.skipBad;
	setOdomYawOffset(a.odomYawOffset, o);
	o.heading.window = a.headingWindow;
	o.progress = &std::cerr;

	const auto summary = spf::importDataset(o);
	std::cout << "wrote " << a.output << "\n";
	if (bag) std::cout << bag->describe();
	std::cout << spf::formatSummary(summary);
	if (!a.gt.empty()) std::cout << "wrote " << a.gt << "\n";
	if (!a.noisyTum.empty()) std::cout << "wrote " << a.noisyTum << "\n";
}

void setupImportCommands(CLI::App& app)
{
	auto args = std::make_shared<ImportArgs>();
	auto* cmd = app.add_subcommand(
		"import",
		"Convert a dataset folder (data.csv + LiDAR CSVs [+ images]) or a ROS 1/ROS 2 bag into an MRPT rawlog");
	cmd->add_option("DATASET_DIR", args->dataset, "Folder with data.csv, or a bag (.bag, .db3, .mcap, ROS 2 bag folder)")
		->required();
	cmd->add_option("-o,--output", args->output, "Output rawlog (gzip)")->required();
	cmd->add_option("--gt", args->gt, "Write the RTK ground truth (TUM, map frame)");
	cmd->add_option("--map", args->map, "Semantic map whose georeference defines the local frame");
	cmd->add_option("--origin", args->origin, "Local frame origin lat,lon[,h] (WGS84 degrees, m)");
	cmd->add_option("--gps-noise", args->noise, "GPS degradation: none | iid:CEP_M | gm[:key=value,...]")
		->capture_default_str();
	cmd->add_option("--gps-white-sigma", args->white, "gm: white noise sigma per axis [m] (1.0)");
	cmd->add_option("--gps-bias-sigma", args->bias, "gm: Gauss-Markov bias sigma per axis [m] (1.0)");
	cmd->add_option("--gps-bias-tau", args->tau, "gm: bias correlation time [s] (30)");
	cmd->add_option("--gps-outlier-rate", args->outRate, "gm: outlier probability (0.005)");
	cmd->add_option("--gps-outlier-dof", args->outDof, "gm: Student-t degrees of freedom (3)");
	cmd->add_option("--gps-outlier-scale", args->outScale, "gm: Student-t scale [m] (4)");
	cmd->add_option("--gps-stated-sigma", args->stated, "1-sigma the fixes state [m] (default: the model's)");
	cmd->add_option("--noisy-gps-tum", args->noisyTum, "Write the degraded fixes (TUM, map frame)");
	cmd->add_option("--seed", args->seed, "Seed of the GPS noise")->capture_default_str();
	cmd->add_option("--every", args->every, "Keep every N-th frame")->capture_default_str();
	cmd->add_option("--frames", args->frames, "Frame index range A:B (A included, B excluded; either may be empty)");
	cmd->add_option("--rate", args->rate, "Nominal frame rate for synthesised timestamps [Hz]")
		->check(spf::cli::inRange(spf::NumericRange::closed(0.01, 1000)))
		->capture_default_str();
	cmd->add_option("--lidar-pose", args->lidarPose, "LiDAR on the robot: x,y,z,yaw,pitch,roll (m, deg)");
	cmd->add_option("--camera", args->camera, "Camera YAML (default: built-in cfg/camera/d435i.yaml values)");
	cmd->add_option("--heading-window", args->headingWindow, "GT heading smoothing window [m]")
		->capture_default_str();
	cmd->add_option("--odom-yaw-offset", args->odomYawOffset,
		   "Add to the odometry heading [deg] (180: odometry x axis points backwards), or auto: the measured "
		   "offset rounded to 90 deg, refused when unclear")
		->capture_default_str();
	const char* bagGroup = "ROS bags";
	cmd->add_option("--lidar-topic", args->topics.lidar, "sensor_msgs/LaserScan topic (default: the only one)")
		->group(bagGroup);
	cmd->add_option("--odom-topic", args->topics.odom, "nav_msgs/Odometry topic")->group(bagGroup);
	cmd->add_option("--rtk-topic", args->topics.rtk, "NavSatFix topic of the RTK ground truth")->group(bagGroup);
	cmd->add_option("--gps-topic", args->topics.gps, "NavSatFix topic given to the filter as recorded")->group(bagGroup);
	cmd->add_option("--depth-topic", args->topics.depth, "depth Image topic (16UC1 mm or 32FC1 m)")->group(bagGroup);
	cmd->add_option("--color-topic", args->topics.color, "colour Image/CompressedImage topic")->group(bagGroup);
	cmd->add_option("--mask-topic", args->topics.mask, "instance-mask Image topic (mono16 ids)")->group(bagGroup);
	cmd->add_option("--depth-info-topic", args->topics.depthInfo, "depth CameraInfo topic")->group(bagGroup);
	cmd->add_option("--color-info-topic", args->topics.colorInfo, "colour CameraInfo topic")->group(bagGroup);
	cmd->add_option("--base-frame", args->baseFrame, "TF frame of the robot (default: the odometry's child frame)")
		->group(bagGroup);
	cmd->add_option("--max-age", args->maxAge, "Oldest odometry / fix a scan takes [s]")
		->capture_default_str()
		->group(bagGroup);
	cmd->add_option("--bag-dataset", args->bagDataset, "Keep the bag's converted dataset folder here")->group(bagGroup);
	cmd->add_flag("--skip-bad", args->skipBad, "Skip and count bad frames instead of failing");
	cmd->callback([args] { runImport(*args); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupImportCommands)
