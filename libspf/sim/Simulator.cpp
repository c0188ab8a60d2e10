#include "libspf/sim/Simulator.h"

#include <mrpt/core/Clock.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/io/DatasetObservations.h"
#include "libspf/io/RawlogWriter.h"
#include "libspf/sim/CameraSim.h"
#include "libspf/sim/DatasetExport.h"
#include "libspf/sim/GpsSim.h"
#include "libspf/sim/LidarSim.h"
#include "libspf/sim/OdometrySim.h"
#include "libspf/sim/SurveyExport.h"
#include "libspf/sim/SurveySite.h"
#include "libspf/sim/Trajectory.h"
#include "libspf/sim/World.h"

namespace spf::sim
{
namespace fs = std::filesystem;

namespace
{
enum Stream : std::uint64_t
{
	kWorld = 1,
	kLidar = 2,
	kCamera = 3,
	kGps = 4,
	kOdometry = 5,
	kSurvey = 6
};

const char* kindName(CylinderKind k)
{
	switch (k)
	{
		case CylinderKind::Trunk: return "trunk";
		case CylinderKind::Pole: return "pole";
		case CylinderKind::Weed: return "weed";
		case CylinderKind::Foliage: return "foliage";
		case CylinderKind::HeadlandObject: return "headland_object";
	}
	return "?";
}

// Local ENU frame at one origin -> another (both exact through WGS84).
class FrameChange
{
   public:
	FrameChange(const GeoOrigin& from, const GeoOrigin& to) : m_from(from), m_to(to), m_same(from == to) {}
	TumPose pose(double t, double x, double y, double yaw) const
	{
		if (m_same) return TumPose::planar(t, x, y, yaw);
		const auto p = m_to.toLocal(m_from.toGeodetic({x, y, 0}));
		const auto q = m_to.toLocal(m_from.toGeodetic({x + std::cos(yaw), y + std::sin(yaw), 0}));
		return TumPose::planar(t, p.x, p.y, std::atan2(q.y - p.y, q.x - p.x));
	}

   private:
	GeoOrigin m_from, m_to;
	bool m_same;
};

void writeWorldCsv(const std::string& path, const World& w, const FrameChange& frame)
{
	AtomicFile f(path);
	char line[512];
	f.stream() << "kind,x,y,radius,z0,z1,landmark\n";
	for (const auto& c : w.cylinders)
	{
		const TumPose p = frame.pose(0, c.x, c.y, 0);
		std::snprintf(
			line, sizeof(line), "%s,%.4f,%.4f,%.4f,%.3f,%.3f,", kindName(c.kind), p.x, p.y, c.r, c.z0, c.z1);
		f.stream() << line << (c.landmark >= 0 ? w.site.landmarks[c.landmark].name : std::string()) << "\n";
	}
	for (std::size_t i = 0; i < w.site.landmarks.size(); ++i)
		if (!w.landmarkPresent[i])
		{
			const auto& lm = w.site.landmarks[i];
			const TumPose p = frame.pose(0, lm.x, lm.y, 0);
			std::snprintf(line, sizeof(line), "missing,%.4f,%.4f,0,0,0,", p.x, p.y);
			f.stream() << line << lm.name << "\n";
		}
	f.commit();
}
std::string frameComment(const SimulationSummary& s)
{
	char buf[256];
	std::snprintf(
		buf, sizeof(buf), "local ENU frame at lat %.10f lon %.10f h %.3f (%s)", s.groundTruthOrigin.latDeg(),
		s.groundTruthOrigin.lonDeg(), s.groundTruthOrigin.heightM(),
		s.groundTruthInMapFrame ? "the default map of survey.geojson" : "the simulator's own frame");
	return buf;
}

void writeSummaryJson(const std::string& path, const Scenario& sc, std::uint64_t seed, const SimulationSummary& s)
{
	// No wall-clock time here: the outputs of a seed are byte-identical.
	char buf[2048];
	std::snprintf(
		buf, sizeof(buf),
		"{\n  \"scenario\": \"%s\",\n  \"seed\": %llu,\n  \"origin\": {\"lat\": %.10f, \"lon\": %.10f, \"height\": %.4f},\n"
		"  \"ground_truth_frame\": \"%s\",\n"
		"  \"frames\": %d,\n  \"frame_rate\": %.6f,\n  \"duration_s\": %.3f,\n  \"path_length_m\": %.3f,\n"
		"  \"travelled_m\": %.3f,\n  \"corridors\": %d,\n  \"lidar_scans\": %d,\n  \"odometry\": %d,\n"
		"  \"gps_fixes\": %d,\n  \"gps_outage_frames\": %d,\n  \"camera_frames\": %d,\n"
		"  \"visible_instances\": %ld,\n  \"detections\": %ld,\n  \"false_positives\": %ld,\n"
		"  \"confused_detections\": %ld,\n  \"landmarks\": %d,\n  \"landmarks_present\": %d,\n"
		"  \"landmarks_surveyed\": %d,\n  \"clutter_objects\": %d\n}\n",
		sc.name.c_str(), static_cast<unsigned long long>(seed), s.groundTruthOrigin.latDeg(), s.groundTruthOrigin.lonDeg(),
		s.groundTruthOrigin.heightM(), s.groundTruthInMapFrame ? "survey_map" : "simulator", s.frames, sc.frameRate, s.duration, s.pathLength, s.travelled, s.corridors,
		s.lidarScans, s.odometry, s.gpsFixes, s.gpsOutageFrames, s.cameraFrames, s.visibleInstances, s.detections,
		s.falsePositives, s.confusedDetections, s.landmarks, s.landmarksPresent, s.surveyed, s.clutter);
	writeFileAtomically(path, buf);
}
}  // namespace

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index)
{
	std::seed_seq seq{
		static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(stream),
		static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
	std::uint32_t out[2];
	seq.generate(out, out + 2);
	return (static_cast<std::uint64_t>(out[0]) << 32) | out[1];
}

namespace
{
// Writes survey.geojson, and sets the frame the ground truth is written in: that of the map
// `spf map build survey.geojson` makes (its origin is the survey's centroid, which survey
// noise and removed landmarks move), or the simulator's own if the survey does not build.
std::vector<SurveyedLandmark> writeSurvey(
	const Site& site, const Scenario& sc, std::uint64_t seed, const std::string& outDir, SimulationSummary& sum)
{
	std::mt19937_64 surveyRng(streamSeed(seed, kSurvey));
	auto surveyed = surveyLandmarks(site, sc.survey, surveyRng);
	const std::string surveyPath = (fs::path(outDir) / "survey.geojson").string();
	writeSurveyGeoJson(surveyPath, site, surveyed);
	sum.groundTruthOrigin = site.origin;
	try
	{
		sum.groundTruthOrigin = defaultMapOrigin(surveyPath);
		sum.groundTruthInMapFrame = true;
	}
	catch (const std::exception& e)
	{
		sum.warnings.push_back(
			std::string("the written survey does not build with the default configuration (") + e.what() +
			"); ground truth is in the simulator's frame");
	}
	return surveyed;
}

// A camera frame into the rawlog and the detection counters.
CameraFrame recordCameraFrame(const CameraSim& camera, const TruthSample& s, mrpt::Clock::time_point stamp,
	std::mt19937_64& rng, RawlogWriter& rawlog, SimulationSummary& sum)
{
	CameraFrame frame = camera.render(s, rng);
	sum.visibleInstances += frame.visibleInstances;
	rawlog.write(*camera.toObservation(frame, stamp));
	++sum.cameraFrames;
	for (const auto& d : frame.detections)
	{
		++sum.detections;
		if (d.landmark < 0) ++sum.falsePositives;
		else if (d.cls != d.trueCls)
			++sum.confusedDetections;
	}
	return frame;
}

// What the summary counts once every frame is written.
void countWorld(const Site& site, const World& world, const std::vector<SurveyedLandmark>& surveyed,
	const std::vector<TruthSample>& truth, const std::optional<SerpentinePath>& path, SimulationSummary& sum)
{
	sum.frames = static_cast<int>(truth.size());
	sum.landmarks = static_cast<int>(site.landmarks.size());
	for (bool b : world.landmarkPresent) sum.landmarksPresent += b ? 1 : 0;
	sum.surveyed = static_cast<int>(surveyed.size());
	sum.clutter = static_cast<int>(world.cylinders.size()) - sum.landmarksPresent;
	sum.corridors = path ? path->corridorCount() : 0;
	sum.pathLength = !path ? (truth.empty() ? 0 : truth.back().pathPos - truth.front().pathPos) : path->length();
	sum.duration = truth.empty() ? 0 : truth.back().t;
}
}  // namespace

SimulationSummary runSimulation(
	const Site& site, const Scenario& sc, std::uint64_t seed, const std::string& outDir,
	const std::function<void(double)>& progress)
{
	const auto wallStart = std::chrono::steady_clock::now();
	SimulationSummary sum;
	std::error_code ec;
	fs::create_directories(outDir, ec);
	if (ec) throw Error(outDir + ": cannot create the output folder: " + ec.message());

	const bool onRoute = !sc.trajectory.route.empty();
	std::optional<SerpentinePath> path;
	if (!onRoute) path.emplace(site, sc.trajectory);
	const std::vector<TruthSample> truth = onRoute
		? routeMotion(readTum(sc.trajectory.route), sc.trajectory, sc.frameRate)
		: simulateMotion(*path, sc.trajectory, sc.events, sc.frameRate);
	std::mt19937_64 worldRng(streamSeed(seed, kWorld));
	const double clearance = sc.world.pathClearance;
	const World world = buildWorld(site, sc.world, worldRng, [&](double x, double y, double r) {
		if (path) return path->near(x, y, clearance + r);
		const double c2 = (clearance + r) * (clearance + r);
		for (const auto& s : truth)
			if ((s.x - x) * (s.x - x) + (s.y - y) * (s.y - y) < c2) return true;
		return false;
	});

	const LidarSim lidar(world, sc.lidar);
	const CameraSim camera(world, sc.camera);
	GpsSim gps(sc.gps, streamSeed(seed, kGps), site);
	OdometrySim odometry(sc.odometry);
	std::mt19937_64 odoRng(streamSeed(seed, kOdometry));

	// Survey first: it fixes the frame the ground truth is written in.
	const auto surveyed = writeSurvey(site, sc, seed, outDir, sum);
	const FrameChange toOutput(site.origin, sum.groundTruthOrigin);
	writeWorldCsv((fs::path(outDir) / "world.csv").string(), world, toOutput);

	RawlogWriter rawlog((fs::path(outDir) / "run.rawlog").string(), sc.output.rawlogCompression);
	std::unique_ptr<DatasetWriter> dataset;
	if (sc.output.dataset)
		dataset = std::make_unique<DatasetWriter>(
			(fs::path(outDir) / "dataset").string(), camera.cameraConfig(), sc.lidar.statedMount(), sum.groundTruthOrigin);

	std::vector<TumPose> gt, noisyGps;
	for (std::size_t i = 0; i < truth.size(); ++i)
	{
		const TruthSample& s = truth[i];
		const auto stamp = mrpt::Clock::fromDouble(sc.timeOrigin + s.t);
		const double tumTime = mrpt::Clock::toDouble(stamp);
		gt.push_back(toOutput.pose(tumTime, s.x, s.y, s.yaw));
		if (i > 0 && !s.teleported) sum.travelled += std::hypot(s.x - truth[i - 1].x, s.y - truth[i - 1].y);

		std::mt19937_64 lidarRng(streamSeed(seed, kLidar, i));
		const LidarScan scan = lidar.scan(s, lidarRng);
		rawlog.write(*lidar.toObservation(scan, stamp));
		++sum.lidarScans;

		const mrpt::poses::CPose2D odo = odometry.step(s, odoRng);
		rawlog.write(*makeOdometryObservation(odo.x(), odo.y(), odo.phi(), stamp));
		++sum.odometry;

		const auto fix = gps.step(static_cast<int>(i), s, stamp);
		if (fix)
		{
			rawlog.write(*makeGpsObservation(fix->fix));
			noisyGps.push_back(toOutput.pose(tumTime, fix->east, fix->north, 0.0));
			++sum.gpsFixes;
		}
		else if (sc.gps.enabled && static_cast<int>(i) % sc.gps.every == 0)
			++sum.gpsOutageFrames;

		CameraFrame frame;
		const bool cameraFrame = sc.camera.enabled && static_cast<int>(i) % sc.camera.every == 0;
		if (cameraFrame)
		{
			std::mt19937_64 camRng(streamSeed(seed, kCamera, i));
			frame = recordCameraFrame(camera, s, stamp, camRng, rawlog, sum);
		}
		if (dataset)
		{
			double ax, ay;
			gps.antenna(s, ax, ay);
			const InstanceMask mask = cameraFrame ? camera.instanceMask(frame) : InstanceMask{};
			const LidarScanCsv csvScan = lidar.toCsvScan(scan);
			DatasetWriter::Frame df;
			df.index = static_cast<int>(i);
			df.stamp = stamp;
			df.rtk = site.origin.toGeodetic({ax, ay, sc.gps.z});
			df.odomX = odo.x();
			df.odomY = odo.y();
			df.odomYaw = odo.phi();
			df.scan = &csvScan;
			df.depth = cameraFrame ? &frame.depth : nullptr;
			df.mask = cameraFrame ? &mask : nullptr;
			df.gps = fix ? &fix->fix : nullptr;
			dataset->write(df);
		}
		if (progress && (i % 50 == 0 || i + 1 == truth.size())) progress(static_cast<double>(i + 1) / truth.size());
	}
	rawlog.close();
	if (dataset) dataset->finish();

	const std::vector<std::string> comments{
		"ground truth of simulated scenario '" + sc.name + "', seed " + std::to_string(seed), frameComment(sum)};
	writeTum((fs::path(outDir) / "ground_truth.tum").string(), gt, comments);
	writeTum((fs::path(outDir) / "noisy_gps.tum").string(), noisyGps, {"noisy GPS fixes given to the filter", frameComment(sum)});

	countWorld(site, world, surveyed, truth, path, sum);
	writeSummaryJson((fs::path(outDir) / "summary.json").string(), sc, seed, sum);
	sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
	return sum;
}
}  // namespace spf::sim
