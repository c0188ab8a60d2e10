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

// The ground-truth motion: along a recorded route, or along a serpentine path through the
// site with the scenario's events.
struct PlannedMotion
{
	std::optional<SerpentinePath> path;  //!< none on a route
	std::vector<TruthSample> truth;
};

PlannedMotion planMotion(const Site& site, const Scenario& sc)
{
	PlannedMotion m;
	if (!sc.trajectory.route.empty())
		m.truth = routeMotion(readTum(sc.trajectory.route), sc.trajectory, sc.frameRate);
	else
	{
		m.path.emplace(site, sc.trajectory);
		m.truth = simulateMotion(*m.path, sc.trajectory, sc.events, sc.frameRate);
	}
	return m;
}

// The world, its clutter kept clear of the path (on a route: of the route's poses).
World buildWorldAround(const Site& site, const Scenario& sc, std::uint64_t seed, const PlannedMotion& m)
{
	std::mt19937_64 worldRng(streamSeed(seed, kWorld));
	const double clearance = sc.world.pathClearance;
	return buildWorld(site, sc.world, worldRng, [&](double x, double y, double r) {
		if (m.path) return m.path->near(x, y, clearance + r);
		const double c2 = (clearance + r) * (clearance + r);
		for (const auto& s : m.truth)
			if ((s.x - x) * (s.x - x) + (s.y - y) * (s.y - y) < c2) return true;
		return false;
	});
}

// The simulated sensors of the robot, each with its own random stream.
struct Sensors
{
	LidarSim lidar;
	CameraSim camera;
	GpsSim gps;
	OdometrySim odometry;
	std::mt19937_64 odometryRng;

	Sensors(const Site& site, const World& world, const Scenario& sc, std::uint64_t seed)
		: lidar(world, sc.lidar),
		  camera(world, sc.camera),
		  gps(sc.gps, streamSeed(seed, kGps), site),
		  odometry(sc.odometry),
		  odometryRng(streamSeed(seed, kOdometry))
	{
	}
};

// Writes each frame the sensors see: into the rawlog, the dataset folder (optional), and the
// ground-truth and GPS trajectories (in the output frame), counting into the summary.
class FrameRecorder
{
   public:
	FrameRecorder(const Site& site, const Scenario& sc, std::uint64_t seed, const std::string& outDir, Sensors& sensors,
		const FrameChange& toOutput, SimulationSummary& sum)
		: m_site(site),
		  m_sc(sc),
		  m_seed(seed),
		  m_sensors(sensors),
		  m_toOutput(toOutput),
		  m_sum(sum),
		  m_rawlog((fs::path(outDir) / "run.rawlog").string(), sc.output.rawlogCompression)
	{
		if (sc.output.dataset)
			m_dataset = std::make_unique<DatasetWriter>((fs::path(outDir) / "dataset").string(),
				sensors.camera.cameraConfig(), sc.lidar.statedMount(), sum.groundTruthOrigin);
	}

	void record(std::size_t i, const TruthSample& s)
	{
		const auto stamp = mrpt::Clock::fromDouble(m_sc.timeOrigin + s.t);
		const double tumTime = mrpt::Clock::toDouble(stamp);
		m_gt.push_back(m_toOutput.pose(tumTime, s.x, s.y, s.yaw));

		std::mt19937_64 lidarRng(streamSeed(m_seed, kLidar, i));
		const LidarScan scan = m_sensors.lidar.scan(s, lidarRng);
		m_rawlog.write(*m_sensors.lidar.toObservation(scan, stamp));
		++m_sum.lidarScans;

		const mrpt::poses::CPose2D odo = m_sensors.odometry.step(s, m_sensors.odometryRng);
		m_rawlog.write(*makeOdometryObservation(odo.x(), odo.y(), odo.phi(), stamp));
		++m_sum.odometry;

		const auto fix = m_sensors.gps.step(static_cast<int>(i), s, stamp);
		if (fix)
		{
			m_rawlog.write(*makeGpsObservation(fix->fix));
			m_noisyGps.push_back(m_toOutput.pose(tumTime, fix->east, fix->north, 0.0));
			++m_sum.gpsFixes;
		}
		else if (m_sc.gps.enabled && static_cast<int>(i) % m_sc.gps.every == 0)
			++m_sum.gpsOutageFrames;

		CameraFrame frame;
		const bool cameraFrame = m_sc.camera.enabled && static_cast<int>(i) % m_sc.camera.every == 0;
		if (cameraFrame)
		{
			std::mt19937_64 camRng(streamSeed(m_seed, kCamera, i));
			frame = recordCameraFrame(m_sensors.camera, s, stamp, camRng, m_rawlog, m_sum);
		}
		if (m_dataset) writeDatasetFrame(i, s, stamp, scan, odo, fix ? &fix->fix : nullptr, cameraFrame ? &frame : nullptr);
	}

	// Closes the rawlog and the dataset folder, and writes ground_truth.tum and noisy_gps.tum.
	void finish(const std::string& outDir)
	{
		m_rawlog.close();
		if (m_dataset) m_dataset->finish();
		const std::vector<std::string> comments{
			"ground truth of simulated scenario '" + m_sc.name + "', seed " + std::to_string(m_seed), frameComment(m_sum)};
		writeTum((fs::path(outDir) / "ground_truth.tum").string(), m_gt, comments);
		writeTum((fs::path(outDir) / "noisy_gps.tum").string(), m_noisyGps,
			{"noisy GPS fixes given to the filter", frameComment(m_sum)});
	}

   private:
	// The frame in the dataset layout `spf import` reads: the antenna's true position as the RTK
	// fix, the odometry, the scan as CSV, and on camera frames the depth image and instance mask.
	void writeDatasetFrame(std::size_t i, const TruthSample& s, mrpt::Clock::time_point stamp, const LidarScan& scan,
		const mrpt::poses::CPose2D& odo, const GpsFix* fix, const CameraFrame* frame)
	{
		double ax, ay;
		m_sensors.gps.antenna(s, ax, ay);
		const InstanceMask mask = frame ? m_sensors.camera.instanceMask(*frame) : InstanceMask{};
		const LidarScanCsv csvScan = m_sensors.lidar.toCsvScan(scan);
		DatasetWriter::Frame df;
		df.index = static_cast<int>(i);
		df.stamp = stamp;
		df.rtk = m_site.origin.toGeodetic({ax, ay, m_sc.gps.z});
		df.odomX = odo.x();
		df.odomY = odo.y();
		df.odomYaw = odo.phi();
		df.scan = &csvScan;
		df.depth = frame ? &frame->depth : nullptr;
		df.mask = frame ? &mask : nullptr;
		df.gps = fix;
		m_dataset->write(df);
	}

	const Site& m_site;
	const Scenario& m_sc;
	std::uint64_t m_seed;
	Sensors& m_sensors;
	const FrameChange& m_toOutput;
	SimulationSummary& m_sum;
	RawlogWriter m_rawlog;
	std::unique_ptr<DatasetWriter> m_dataset;
	std::vector<TumPose> m_gt, m_noisyGps;
};

// The distance the robot travelled [m] (a teleport, as a kidnapping, does not count).
double travelledDistance(const std::vector<TruthSample>& truth)
{
	double travelled = 0;
	for (std::size_t i = 1; i < truth.size(); ++i)
		if (!truth[i].teleported) travelled += std::hypot(truth[i].x - truth[i - 1].x, truth[i].y - truth[i - 1].y);
	return travelled;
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
	sum.travelled = travelledDistance(truth);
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

	const PlannedMotion motion = planMotion(site, sc);
	const World world = buildWorldAround(site, sc, seed, motion);
	Sensors sensors(site, world, sc, seed);

	// Survey first: it fixes the frame the ground truth is written in.
	const auto surveyed = writeSurvey(site, sc, seed, outDir, sum);
	const FrameChange toOutput(site.origin, sum.groundTruthOrigin);
	writeWorldCsv((fs::path(outDir) / "world.csv").string(), world, toOutput);

	FrameRecorder recorder(site, sc, seed, outDir, sensors, toOutput, sum);
	const auto& truth = motion.truth;
	for (std::size_t i = 0; i < truth.size(); ++i)
	{
		recorder.record(i, truth[i]);
		if (progress && (i % 50 == 0 || i + 1 == truth.size())) progress(static_cast<double>(i + 1) / truth.size());
	}
	recorder.finish(outDir);

	countWorld(site, world, surveyed, truth, motion.path, sum);
	writeSummaryJson((fs::path(outDir) / "summary.json").string(), sc, seed, sum);
	sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
	return sum;
}
}  // namespace spf::sim
