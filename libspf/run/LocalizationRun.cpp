#include "libspf/run/LocalizationRun.h"

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <sys/resource.h>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/core/YamlBase.h"
#include "libspf/eval/TrajectoryEvaluation.h"
#include "libspf/geometry/VineyardLayout.h"
#include "libspf/eval/VineyardMetrics.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/RawlogWriter.h"
#include "libspf/localization/Localizer.h"
#include "libspf/run/StockAppConfig.h"
#include "libspf/map/CSemanticWallMap.h"

namespace spf
{
namespace
{
using SteadyClock = std::chrono::steady_clock;

double msSince(SteadyClock::time_point t0)
{
	return std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
}

// The peak resident memory of the process so far [MB].
double peakRssMb()
{
	rusage u{};
	getrusage(RUSAGE_SELF, &u);
	return double(u.ru_maxrss) / 1024.0;  // kB on Linux
}

TimingStats statsOf(std::vector<double> v)
{
	TimingStats s;
	if (v.empty()) return s;
	for (double x : v) s.totalMs += x;
	s.meanMs = s.totalMs / static_cast<double>(v.size());
	std::sort(v.begin(), v.end());
	s.p95Ms = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * v.size())) - 1)];
	s.maxMs = v.back();
	return s;
}

std::string fmt(const char* f, double v)
{
	char buf[64];
	std::snprintf(buf, sizeof(buf), f, v);
	return buf;
}

/** Receives every initialised step of the forward pass. */
class IStepSink
{
   public:
	virtual ~IStepSink() = default;
	virtual void onStep(double t, const LocalizerStep& step) = 0;
	virtual void finish() {}
};

class StepsCsvSink : public IStepSink
{
   public:
	explicit StepsCsvSink(const std::string& path) : m_file(path), m_out(m_file.stream())
	{
		m_out << "t,x,y,yaw,std_x,std_y,std_yaw_deg,particles,ess,resampled,rotation_scale,rotation_scale_std,"
				 "translation_scale,translation_scale_std,gps_bias_x,gps_bias_y,gps_used,gps_outlier,beams_pole,beams_trunk,beams_background,"
				 "correct_hits,wrong_hits,misses,background_hits,background_misses,beams_free,free_space_hits,landmarks,gps_residual,"
				 "frontend_ms,likelihood_ms,prediction_resampling_ms\n";
	}
	void onStep(double t, const LocalizerStep& s) override
	{
		std::size_t byClass[kNumClasses] = {0, 0, 0}, freeBeams = 0;
		for (const auto& b : s.scan->beams)
		{
			// Free-space beams (no return, range +inf) are counted apart from the background returns.
			if (b.isFreeSpace()) ++freeBeams;
			else ++byClass[classIndex(b.cls)];
		}
		const auto& e = s.estimate;
		const auto& b = s.atEstimate;
		char line[640];
		std::snprintf(line, sizeof(line),
			"%.6f,%.4f,%.4f,%.5f,%.4f,%.4f,%.3f,%zu,%.4f,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%d,%d,%zu,%zu,%zu,%d,%d,%d,%d,%d,%zu,%d,%d,%s,%.3f,"
			"%.3f,%.3f\n",
			t, e.pose.x, e.pose.y, e.pose.phi, std::sqrt(e.cov(0, 0)), std::sqrt(e.cov(1, 1)),
			mrpt::RAD2DEG(std::sqrt(e.cov(2, 2))), e.particles, s.ess, s.resampled ? 1 : 0, e.rotationScale,
			e.rotationScaleStd, e.translationScale, e.translationScaleStd, e.gpsBias.x, e.gpsBias.y, s.gpsUsed ? 1 : 0, s.gpsOutlier ? 1 : 0,
			byClass[classIndex(LandmarkClass::Pole)], byClass[classIndex(LandmarkClass::Trunk)],
			byClass[classIndex(LandmarkClass::Background)], b.correctHits, b.wrongHits, b.misses, b.backgroundHits,
			b.backgroundMisses, freeBeams, b.freeSpaceHits, b.landmarksUsed, s.gpsResidual ? fmt("%.4f", *s.gpsResidual).c_str() : "",
			s.timeFrontEndMs, s.timeLikelihoodMs, s.timeFilterMs - s.timeLikelihoodMs);
		m_out << line;
	}
	void finish() override { m_file.commit(); }

   private:
	AtomicFile m_file;	// a failed run never leaves a truncated steps.csv under its name
	std::ostream& m_out;
};

// The semantic rawlog in the classic action/sensory-frame layout, which every MRPT tool
// (pf-localization included) reads. The action is the odometry increment with its heading
// change and distance corrected by the filter's rotation and translation scales at that instant
// (causal estimates), with our motion model's noise for that increment and the rotation scale's
// uncertainty (stockMotionModel): what of the calibration MRPT's pose-only particles can use.
// The GPS fix rides in the scan.
class SemanticRawlogSink : public IStepSink
{
   public:
	SemanticRawlogSink(const std::string& path, const TOdometryMotionOptions& motion)
		: m_motion(motion), m_out(path)
	{
	}
	void onStep(double, const LocalizerStep& s) override
	{
		const auto inc = s.odometryIncrement.value_or(mrpt::poses::CPose2D());
		const double k = s.estimate.translationScale;
		const mrpt::poses::CPose2D corrected(k * inc.x(), k * inc.y(), s.estimate.rotationScale * inc.phi());
		mrpt::obs::CActionCollection actions;
		mrpt::obs::CActionRobotMovement2D move;
		move.computeFromOdometry(corrected,
			stockMotionModel(m_motion, inc, s.estimate.rotationScale, s.estimate.rotationScaleStd));
		move.timestamp = s.scan->timestamp;
		actions.insert(move);
		auto scan = CObservationSemanticScan::Create(*s.scan);
		// The filter's update rule (update_min_d / update_min_a_deg) in the file itself: a scan
		// the filter did not score goes out without beams and landmarks, so MRPT's filter, which
		// weights every observation, scores only its GPS fix there.
		if (!s.scanScored)
		{
			scan->beams.clear();
			scan->landmarks.clear();
		}
		if (s.fix && s.geodeticFix)
		{
			scan->hasGps = true;
			scan->gps = *s.geodeticFix;
			scan->gpsSigma = s.fix->sigma;
		}
		mrpt::obs::CSensoryFrame sf;
		sf.insert(scan);
		m_out.write(actions);
		m_out.write(sf);
	}
	void finish() override { m_out.close(); }

   private:
	TOdometryMotionOptions m_motion;
	RawlogWriter m_out;  // atomic: a partial file never carries the final name
};

void evaluate(const std::string& gtPath, const std::vector<TumPose>& est, const MapGeometry& map,
	std::optional<double>& ape, std::optional<double>& corridor)
{
	// evo's defaults: association within 0.01 s, no alignment, translation part.
	const auto evaluation = eval::evaluateTrajectories(readTum(gtPath), est, eval::EvaluationOptions{});
	ape = evaluation.apeTranslation.rmse;
	try
	{
		const VineyardLayout layout(map);
		const auto v = eval::computeVineyardMetrics(
			layout, eval::planarPositions(evaluation.ref), eval::planarPositions(evaluation.est));
		if (v.inRowPoses > 0) corridor = v.corridorCorrectFraction;
	}
	catch (const Error&)
	{
		// a map without two rows has no corridors
	}
}

/** A warning for camera frames whose mask file was missing (empty when none was). */
std::string missingMasksWarning(const frontend::MissingMaskFiles& missing, std::size_t cameraFrames)
{
	if (missing.frames == 0) return {};
	return std::to_string(missing.frames) + " of " + std::to_string(cameraFrames) +
		   " camera frames found no mask file (first: " + missing.first + "): they ran without camera landmarks";
}

std::vector<TumPose> toTum(const std::vector<PoseGaussian>& poses)
{
	std::vector<TumPose> out;
	out.reserve(poses.size());
	for (const auto& p : poses) out.push_back(TumPose::planar(p.t, p.pose.x, p.pose.y, p.pose.phi));
	return out;
}
/** The step sinks the setup asks for: steps.csv in the output directory, the semantic rawlog. */
std::vector<std::unique_ptr<IStepSink>> openSinks(const LocalizationRunSetup& setup, const TLocalizerConfig& config)
{
	std::vector<std::unique_ptr<IStepSink>> sinks;
	if (!setup.outDir.empty())
	{
		requireWritableDirectory(setup.outDir);
		sinks.push_back(std::make_unique<StepsCsvSink>(setup.outDir + "/steps.csv"));
	}
	if (!setup.semanticRawlogPath.empty())
		sinks.push_back(std::make_unique<SemanticRawlogSink>(setup.semanticRawlogPath, config.motion));
	if (!setup.stockAppIniPath.empty() && setup.semanticRawlogPath.empty())
		throw Error("the stock-app ini needs the semantic rawlog (--export-semantic-rawlog)");
	return sinks;
}

/** The stock pf-localization app's ini, started at the first step's GPS fix. */
void writeStockAppIniAt(const LocalizationRunSetup& setup, const LocalizerStep& first, const TLocalizerConfig& config)
{
	namespace fs = std::filesystem;
	StockAppIniSetup ini;
	ini.mapPath = fs::absolute(setup.mapPath).string();
	ini.semanticRawlogPath = fs::absolute(setup.semanticRawlogPath).string();
	ini.logOutputDir = fs::absolute(setup.stockAppIniPath).parent_path().string() + "/pf-localization-out";
	ini.firstFix = first.fix->position;
	ini.firstFixSigma = first.fix->sigma;
	writeStockAppIni(setup.stockAppIniPath, ini, config);
}

/** Per-step timings and particle counts of the forward pass, summarised at its end. */
struct StepTimes
{
	std::vector<double> front, filter, likelihood, prediction;
	double sumParticles = 0;
};

/** Adds an initialised step to the result: its pose, beam counts, timings and filter counters. */
void recordStep(double t, const LocalizerStep& step, LocalizationRunResult& result, StepTimes& times)
{
	++result.steps;
	const auto& e = step.estimate;
	result.trajectory.push_back(TumPose::planar(t, e.pose.x, e.pose.y, e.pose.phi));
	for (const auto& b : step.scan->beams)
		(b.isFreeSpace() ? result.freeBeams : b.cls == LandmarkClass::Background ? result.backgroundBeams : result.semanticBeams)++;
	times.front.push_back(step.timeFrontEndMs);
	times.filter.push_back(step.timeFilterMs);
	times.likelihood.push_back(step.timeLikelihoodMs);
	times.prediction.push_back(step.timeFilterMs - step.timeLikelihoodMs);
	times.sumParticles += static_cast<double>(e.particles);
	result.maxParticles = std::max(result.maxParticles, e.particles);
	result.resamplings += step.resampled ? 1 : 0;
	result.gpsOutliers += step.gpsOutlier ? 1 : 0;
	result.movesAcrossRows += step.wholeSetMove == WholeSetMove::AcrossRows ? 1 : 0;
	result.turnsRound += step.wholeSetMove == WholeSetMove::TurnedRound ? 1 : 0;
	result.finalRotationScale = e.rotationScale;
	result.finalRotationScaleStd = e.rotationScaleStd;
	result.finalTranslationScale = e.translationScale;
	result.finalTranslationScaleStd = e.translationScaleStd;
}

/** The map's bounding box, where the robot's GPS fixes can be. */
RawlogFrameReader::GpsRegion gpsRegionOf(const MapGeometry& g)
{
	RawlogFrameReader::GpsRegion r;
	r.origin = g.origin;
	if (g.landmarks.empty()) return r;
	r.xmin = r.xmax = g.landmarks.front().x;
	r.ymin = r.ymax = g.landmarks.front().y;
	for (const auto& l : g.landmarks)
	{
		r.xmin = std::min(r.xmin, l.x);
		r.xmax = std::max(r.xmax, l.x);
		r.ymin = std::min(r.ymin, l.y);
		r.ymax = std::max(r.ymax, l.y);
	}
	return r;
}

/** The reader's integrity report; an error when the rawlog gave no observation or no GPS fix. */
void finishReading(const LocalizationRunSetup& setup, const RawlogFrameReader& reader,
	std::size_t framesWithOdometry, std::size_t framesWithGps, LocalizationRunResult& result)
{
	result.truncation = reader.truncation();
	result.rejectedOdometry = reader.rejected().odometry;
	result.rejectedGps = reader.rejected().gps;
	result.warnings = reader.warnings();
	for (const auto& w : result.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
	if (result.frames == 0) throw Error(setup.rawlogPath + ": rawlog has no observations");
	if (result.steps == 0 && framesWithGps == 0 && reader.rejected().gps > 0)
		throw Error(
			setup.rawlogPath + ": every GPS fix of the rawlog was rejected (" + std::to_string(reader.rejected().gps) +
			"; first: " + reader.rejected().first + "): the filter cannot be initialised");
	if (result.steps == 0)
		throw Error(setup.rawlogPath + ": no GPS fix in the rawlog: the filter cannot be initialised");
	if (framesWithOdometry == 0)
		std::fprintf(stderr, "warning: %s has no odometry: motion is noise only\n", setup.rawlogPath.c_str());
}

/** The smoother: the filter's ancestry weighted by the final particles (ParticleGenealogy). */
void smoothTrajectory(const Localizer& localizer, LocalizationRunResult& result)
{
	const auto s0 = SteadyClock::now();
	const auto smoothed = localizer.filter().smoothedTrajectory();
	if (smoothed.size() != result.trajectory.size())
		throw Error("smoother: " + std::to_string(smoothed.size()) + " smoothed poses for " +
			std::to_string(result.trajectory.size()) + " filter steps");
	result.smoothedTrajectory = toTum(smoothed);
	result.smoothWallTimeS = msSince(s0) / 1000.0;
	result.smootherMb = localizer.filter().genealogyMegabytes();
}

nlohmann::ordered_json summaryJson(
	const LocalizationRunSetup& setup, const LocalizationRunResult& result, const RawlogFrameReader& reader)
{
	nlohmann::ordered_json j;
	j["map"] = setup.mapPath;
	j["rawlog"] = setup.rawlogPath;
	j["config"] = setup.configPath;
	j["seed"] = setup.seed;
	j["frontend"] = result.frontEnd;
	j["frames"] = result.frames;
	j["steps"] = result.steps;
	j["semantic_beams"] = result.semanticBeams;
	j["background_beams"] = result.backgroundBeams;
	j["free_beams"] = result.freeBeams;
	j["mean_particles"] = result.meanParticles;
	j["max_particles"] = result.maxParticles;
	j["resamplings"] = result.resamplings;
	j["gps_outliers"] = result.gpsOutliers;
	j["moves_across_rows"] = result.movesAcrossRows;
	j["turns_round"] = result.turnsRound;
	j["final_rotation_scale"] = result.finalRotationScale;
	j["final_rotation_scale_std"] = result.finalRotationScaleStd;
	j["final_translation_scale"] = result.finalTranslationScale;
	j["final_translation_scale_std"] = result.finalTranslationScaleStd;
	auto timing = [](const TimingStats& s) {
		return nlohmann::ordered_json{
			{"mean_ms", s.meanMs}, {"p95_ms", s.p95Ms}, {"max_ms", s.maxMs}, {"total_ms", s.totalMs}};
	};
	j["timing"] = {{"frontend", timing(result.frontEndTime)}, {"filter", timing(result.filterTime)},
		{"likelihood", timing(result.likelihoodTime)},
		{"prediction_resampling", timing(result.predictionResamplingTime)}, {"wall_s", result.wallTimeS}};
	if (setup.smooth) j["timing"]["smoother_wall_s"] = result.smoothWallTimeS;
	j["memory"] = {{"max_rss_mb", result.maxRssMb}};
	if (setup.smooth) j["memory"]["smoother_ancestry_mb"] = result.smootherMb;
	if (result.apeRmse) j["ape_rmse_m"] = *result.apeRmse;
	if (result.corridorCorrect) j["corridor_correct"] = *result.corridorCorrect;
	if (result.smoothedApeRmse) j["smoothed_ape_rmse_m"] = *result.smoothedApeRmse;
	if (result.smoothedCorridorCorrect) j["smoothed_corridor_correct"] = *result.smoothedCorridorCorrect;
	j["camera_frames"] = result.cameraFrames;
	j["frames_without_masks"] = result.framesWithoutMasks;
	j["rawlog_integrity"] = {{"frames_read", reader.framesRead()}, {"truncated", result.truncation.has_value()},
		{"rejected_odometry", result.rejectedOdometry}, {"rejected_gps", result.rejectedGps},
		{"warnings", result.warnings}};
	return j;
}

/** The output directory's trajectories and summary.json. */
void writeOutputs(const LocalizationRunSetup& setup, const LocalizationRunResult& result, const RawlogFrameReader& reader)
{
	const std::vector<std::string> header = {"spf localize: map " + setup.mapPath + ", rawlog " + setup.rawlogPath +
		", config " + setup.configPath + ", seed " + std::to_string(setup.seed)};
	writeTum(setup.outDir + "/trajectory.tum", result.trajectory, header);
	if (setup.smooth)
	{
		auto h = header;
		h.push_back("smoothed: every step weighted by the final particles that descend from it");
		writeTum(setup.outDir + "/trajectory_smoothed.tum", result.smoothedTrajectory, h);
	}
	writeFileAtomically(setup.outDir + "/summary.json",
		summaryJson(setup, result, reader).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}
}  // namespace

LocalizationRunResult runLocalization(const LocalizationRunSetup& setup)
{
	const auto wall0 = SteadyClock::now();
	// A configuration may derive from another (`base:`, libspf/core/YamlBase.h).
	const YAML::Node yaml = loadYamlWithBase(setup.configPath);
	TLocalizerConfig config;
	config.loadFromYaml(yaml, setup.configPath);

	// The map file holds the geometry; the likelihood options are the config's.
	auto map = CSemanticWallMap::loadFromFile(setup.mapPath);
	map->likelihoodOptions = config.likelihood;
	std::shared_ptr<const CSemanticWallMap> constMap = map;

	Localizer localizer(constMap, config, setup.configPath);
	if (setup.smooth) localizer.keepGenealogy();
	mrpt::random::CRandomGenerator rng(static_cast<uint32_t>(setup.seed));
	std::vector<std::unique_ptr<IStepSink>> sinks = openSinks(setup, config);

	LocalizationRunResult result;
	result.frontEnd = localizer.frontEndName();
	RawlogFrameReader reader(setup.rawlogPath, setup.strict);
	reader.setGpsRegion(gpsRegionOf(map->geometry()));
	StepTimes times;
	std::size_t framesWithOdometry = 0, framesWithGps = 0, lastProgress = 0;

	RawlogFrame frame;
	while (reader.next(frame))
	{
		if (setup.maxFrames && result.frames >= setup.maxFrames) break;
		++result.frames;
		const double t = frame.stamp();
		if (frame.odometry) ++framesWithOdometry;
		if (frame.gps) ++framesWithGps;
		if (frame.camera) ++result.cameraFrames;
		const LocalizerStep step = localizer.step(frame, rng);
		if (!step.initialised) continue;
		if (result.steps == 0 && !setup.stockAppIniPath.empty()) writeStockAppIniAt(setup, step, config);
		recordStep(t, step, result, times);
		for (auto& sink : sinks) sink->onStep(t, step);

		if (setup.progress && result.frames - lastProgress >= 50)
		{
			lastProgress = result.frames;
			std::fprintf(stderr, "\rlocalize: frame %zu  t %.1f s  rotation scale %.3f  ", result.frames,
				t - result.trajectory.front().t, step.estimate.rotationScale);
		}
	}
	if (setup.progress) std::fprintf(stderr, "\n");
	finishReading(setup, reader, framesWithOdometry, framesWithGps, result);
	const auto missingMasks = localizer.missingMaskFiles();
	result.framesWithoutMasks = missingMasks.frames;
	if (const auto w = missingMasksWarning(missingMasks, result.cameraFrames); !w.empty())
		std::fprintf(stderr, "warning: %s\n", w.c_str());

	result.frontEndTime = statsOf(times.front);
	result.filterTime = statsOf(times.filter);
	result.likelihoodTime = statsOf(times.likelihood);
	result.predictionResamplingTime = statsOf(times.prediction);
	result.meanParticles = times.sumParticles / static_cast<double>(result.steps);
	result.wallTimeS = msSince(wall0) / 1000.0;

	if (setup.smooth) smoothTrajectory(localizer, result);

	if (!setup.gtPath.empty())
	{
		evaluate(setup.gtPath, result.trajectory, map->geometry(), result.apeRmse, result.corridorCorrect);
		if (setup.smooth)
			evaluate(setup.gtPath, result.smoothedTrajectory, map->geometry(), result.smoothedApeRmse,
				result.smoothedCorridorCorrect);
	}

	result.maxRssMb = peakRssMb();
	if (!setup.outDir.empty()) writeOutputs(setup, result, reader);
	// The outputs get their final names only once everything is written.
	for (auto& sink : sinks) sink->finish();
	return result;
}

std::string formatRunSummary(const LocalizationRunResult& r)
{
	char buf[1024];
	std::string s;
	std::snprintf(buf, sizeof(buf),
		"frames %zu, filter steps %zu, front-end %s, semantic beams %zu, background beams %zu\n"
		"particles: mean %.0f, max %zu; resamplings %zu, GPS outliers %zu; rotation scale %.3f +- %.3f, translation scale %.3f +- %.3f\n"
		"whole-set moves on the GPS evidence: %zu one row over, %zu turned round\n"
		"time per step [ms]: front-end %.3f (p95 %.3f), likelihood %.3f (p95 %.3f), prediction+resampling %.3f "
		"(p95 %.3f)\n"
		"wall time %.2f s\n",
		r.frames, r.steps, r.frontEnd.c_str(), r.semanticBeams, r.backgroundBeams, r.meanParticles, r.maxParticles,
		r.resamplings, r.gpsOutliers, r.finalRotationScale, r.finalRotationScaleStd, r.finalTranslationScale, r.finalTranslationScaleStd,
		r.movesAcrossRows, r.turnsRound, r.frontEndTime.meanMs,
		r.frontEndTime.p95Ms, r.likelihoodTime.meanMs, r.likelihoodTime.p95Ms, r.predictionResamplingTime.meanMs,
		r.predictionResamplingTime.p95Ms, r.wallTimeS);
	s += buf;
	if (!r.smoothedTrajectory.empty())
	{
		std::snprintf(buf, sizeof(buf), "smoother: %.2f s, ancestry %.1f MB\n", r.smoothWallTimeS, r.smootherMb);
		s += buf;
	}
	if (r.apeRmse)
	{
		std::snprintf(buf, sizeof(buf), "APE (translation RMSE, no alignment): %.3f m\n", *r.apeRmse);
		s += buf;
	}
	if (r.corridorCorrect)
	{
		std::snprintf(buf, sizeof(buf), "corridor correct: %.1f %%\n", 100.0 * *r.corridorCorrect);
		s += buf;
	}
	if (r.smoothedApeRmse)
	{
		std::snprintf(buf, sizeof(buf), "smoothed APE (translation RMSE, no alignment): %.3f m\n", *r.smoothedApeRmse);
		s += buf;
	}
	if (r.smoothedCorridorCorrect)
	{
		std::snprintf(buf, sizeof(buf), "smoothed corridor correct: %.1f %%\n", 100.0 * *r.smoothedCorridorCorrect);
		s += buf;
	}
	return s;
}
}  // namespace spf
