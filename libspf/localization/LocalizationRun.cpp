#include "libspf/localization/LocalizationRun.h"

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/YamlBase.h"
#include "libspf/core/YamlOptions.h"
#include "libspf/eval/TrajectoryEvaluation.h"
#include "libspf/geometry/VineyardLayout.h"
#include "libspf/eval/VineyardMetrics.h"
#include "libspf/core/AtomicFile.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/RawlogWriter.h"
#include "libspf/localization/OdometryTracker.h"
#include "libspf/localization/SemanticFrontEnd.h"
#include "libspf/localization/SemanticLocalizer.h"
#include "libspf/localization/StockAppConfig.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
namespace
{
using SteadyClock = std::chrono::steady_clock;

double msSince(SteadyClock::time_point t0)
{
	return std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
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

// A configuration may derive from another (`base:`, libspf/core/YamlBase.h). Its top level
// holds only these sections: a misspelt or stray key is an error, as inside the sections.
YAML::Node loadYaml(const std::string& path)
{
	const YAML::Node root = loadYamlWithBase(path);
	static const char* const kSections[] = {"filter", "motion", "init", "aliasing", "recovery", "likelihood", "frontend"};
	for (const auto& kv : root)
	{
		const auto key = kv.first.as<std::string>();
		if (std::find(std::begin(kSections), std::end(kSections), key) == std::end(kSections))
			throw Error(
				path + ": unknown top-level key '" + key +
				"' (sections: filter, motion, init, aliasing, recovery, likelihood, frontend)");
	}
	return root;
}

// The `likelihood` section overrides the map's likelihood options, through the options'
// own ini loader, so the keys are exactly those of the [MetricMap] _likelihoodOpts section
// of the stock app.
void applyLikelihoodSection(const YAML::Node& root, TSemanticLikelihoodOptions& opts, const std::string& where)
{
	loadOptionsFromYaml(opts, root["likelihood"], where + ": likelihood");
	try
	{
		opts.validate();
	}
	catch (const std::exception& e)
	{
		throw Error(where + ": likelihood: " + e.what());
	}
}

std::string fmt(const char* f, double v)
{
	char buf[64];
	std::snprintf(buf, sizeof(buf), f, v);
	return buf;
}

class StepsCsv
{
   public:
	explicit StepsCsv(const std::string& path) : m_file(path), m_out(m_file.stream())
	{
		m_out << "t,x,y,yaw,std_x,std_y,std_yaw_deg,particles,ess,beams_pole,beams_trunk,beams_background,"
				 "correct_hits,wrong_hits,misses,background_hits,background_misses,n_sem,alpha,gps_residual,"
				 "reseeded,frontend_ms,likelihood_ms,prediction_resampling_ms,corridor_switch\n";
	}
	void write(double t, const LocalizerStep& s, const CObservationSemanticScan& scan, double frontEndMs)
	{
		std::size_t byClass[kNumClasses] = {0, 0, 0};
		for (const auto& b : scan.beams) ++byClass[classIndex(b.cls)];
		const auto& b = s.atEstimate;
		char line[512];
		std::snprintf(line, sizeof(line),
			"%.6f,%.4f,%.4f,%.5f,%.4f,%.4f,%.3f,%zu,%.4f,%zu,%zu,%zu,%d,%d,%d,%d,%d,%d,%.4f,%s,%zu,%.3f,%.3f,%.3f,%d\n", t,
			s.pose.x, s.pose.y, s.pose.phi, std::sqrt(s.cov(0, 0)), std::sqrt(s.cov(1, 1)),
			mrpt::RAD2DEG(std::sqrt(s.cov(2, 2))), s.particles, s.essBeforeResample,
			byClass[classIndex(LandmarkClass::Pole)], byClass[classIndex(LandmarkClass::Trunk)],
			byClass[classIndex(LandmarkClass::Background)], b.correctHits, b.wrongHits, b.misses, b.backgroundHits,
			b.backgroundMisses, b.nSem, b.alpha, s.gpsResidual ? fmt("%.4f", *s.gpsResidual).c_str() : "", s.reseeded,
			frontEndMs, s.timeLikelihoodMs, s.timeFilterMs - s.timeLikelihoodMs, s.corridorSwitch);
		m_out << line;
	}

	void commit() { m_file.commit(); }

   private:
	AtomicFile m_file;
	std::ostream& m_out;
};
void evaluateAgainstGroundTruth(LocalizationRunResult& result, const std::string& gtPath, const MapGeometry& map)
{
	// evo's defaults: association within 0.01 s, no alignment, translation part.
	const auto evaluation = eval::evaluateTrajectories(readTum(gtPath), result.trajectory, eval::EvaluationOptions{});
	result.apeRmse = evaluation.apeTranslation.rmse;
	// Corridor correctness over the in-row poses, as `spf eval --map` reports it.
	try
	{
		const VineyardLayout layout(map);
		const auto v = eval::computeVineyardMetrics(
			layout, eval::planarPositions(evaluation.ref), eval::planarPositions(evaluation.est));
		if (v.inRowPoses > 0) result.corridorCorrect = v.corridorCorrectFraction;
	}
	catch (const Error&)
	{
		// a map without two rows has no corridors
	}
}
// The semantic rawlog in the classic action/sensory-frame layout, which every MRPT tool
// (pf-localization included) reads; the odometry increment becomes the frame's action.
class SemanticRawlogWriter
{
   public:
	SemanticRawlogWriter(const std::string& path, const TLocalizerOptions& options) : m_out(path), m_options(options) {}
	void write(const std::optional<mrpt::poses::CPose2D>& increment, const CObservationSemanticScan::Ptr& scan)
	{
		mrpt::obs::CActionCollection actions;
		mrpt::obs::CActionRobotMovement2D move;
		move.computeFromOdometry(increment.value_or(mrpt::poses::CPose2D()), m_options.motion);
		move.timestamp = scan->timestamp;
		actions.insert(move);
		mrpt::obs::CSensoryFrame sf;
		sf.insert(scan);
		m_out.write(actions);
		m_out.write(sf);
	}
	void close() { m_out.close(); }

   private:
	RawlogWriter m_out;
	TLocalizerOptions m_options;
};
}  // namespace

LocalizationRunResult runLocalization(const LocalizationRunSetup& setup)
{
	const auto wall0 = SteadyClock::now();
	const YAML::Node config = loadYaml(setup.configPath);

	auto map = CSemanticWallMap::loadFromFile(setup.mapPath);
	applyLikelihoodSection(config, map->likelihoodOptions, setup.configPath);
	std::shared_ptr<const CSemanticWallMap> constMap = map;

	TLocalizerOptions options;
	options.loadFromYaml(config, setup.configPath);
	auto frontEnd = makeSemanticFrontEnd(config["frontend"], constMap, setup.configPath);
	SemanticLocalizer localizer(constMap, options, setup.seed);

	std::unique_ptr<StepsCsv> csv;
	if (!setup.outDir.empty())
	{
		requireWritableDirectory(setup.outDir);
		csv = std::make_unique<StepsCsv>(setup.outDir + "/steps.csv");
	}

	std::unique_ptr<SemanticRawlogWriter> semanticOut;
	if (!setup.semanticRawlogPath.empty())
		semanticOut = std::make_unique<SemanticRawlogWriter>(setup.semanticRawlogPath, options);

	LocalizationRunResult result;
	result.frontEnd = frontEnd->name();
	RawlogFrameReader reader(setup.rawlogPath, setup.strict);
	OdometryTracker odometry(options.odometryScale);
	std::optional<mrpt::math::TPose2D> prior;
	std::vector<double> tFront, tFilter, tLik, tPred;
	double sumParticles = 0;
	std::size_t framesWithOdometry = 0, lastProgress = 0;

	RawlogFrame frameData;
	while (reader.next(frameData))
	{
		const RawlogFrame* frame = &frameData;
		if (setup.maxFrames && result.frames >= setup.maxFrames) break;
		++result.frames;
		const double t = mrpt::Clock::toDouble(frame->timestamp);

		std::optional<mrpt::poses::CPose2D> increment;
		if (frame->odometry)
		{
			++framesWithOdometry;
			increment = odometry.update(frame->odometry->odometry);
		}

		const auto tf0 = SteadyClock::now();
		CObservationSemanticScan::Ptr scan = frontEnd->process(*frame, prior);
		const double frontMs = msSince(tf0);
		scan->timestamp = frame->timestamp;
		if (frame->gps)
			if (const auto fix = readGpsFix(*frame->gps, options.gpsUereIfNoSigma))
			{
				scan->hasGps = true;
				scan->gps = fix->position;
				scan->gpsSigma = fix->sigma_m;
			}

		if (semanticOut) semanticOut->write(increment, scan);
		const LocalizerStep step = localizer.step(t, increment, scan);
		if (!step.initialised) continue;
		if (result.steps == 0 && !setup.stockAppIniPath.empty())
		{
			if (setup.semanticRawlogPath.empty())
				throw Error("the stock-app ini needs the semantic rawlog (--export-semantic-rawlog)");
			const auto fix = map->geometry().origin.toLocal(scan->gps);
			namespace fs = std::filesystem;
			StockAppIniSetup ini;
			ini.mapPath = fs::absolute(setup.mapPath).string();
			ini.semanticRawlogPath = fs::absolute(setup.semanticRawlogPath).string();
			ini.logOutputDir = fs::absolute(setup.stockAppIniPath).parent_path().string() + "/pf-localization-out";
			ini.firstFix = {fix.x, fix.y};
			ini.firstFixSigma = options.fixSigma(scan->gpsSigma);
			writeStockAppIni(setup.stockAppIniPath, ini, options, map->likelihoodOptions);
		}
		prior = step.pose;
		++result.steps;
		result.trajectory.push_back(TumPose::planar(t, step.pose.x, step.pose.y, step.pose.phi));
		for (const auto& b : scan->beams)
			(b.cls == LandmarkClass::Background ? result.backgroundBeams : result.semanticBeams)++;
		tFront.push_back(frontMs);
		tFilter.push_back(step.timeFilterMs);
		tLik.push_back(step.timeLikelihoodMs);
		tPred.push_back(step.timeFilterMs - step.timeLikelihoodMs);
		sumParticles += static_cast<double>(step.particles);
		result.maxParticles = std::max(result.maxParticles, step.particles);
		result.reseedings += step.reseeded ? 1 : 0;
		result.corridorSwitches += step.corridorSwitch ? 1 : 0;
		if (csv) csv->write(t, step, *scan, frontMs);

		if (setup.progress && result.frames - lastProgress >= 50)
		{
			lastProgress = result.frames;
			std::fprintf(stderr, "\rlocalize: frame %zu  t %.1f s  particles %zu  ", result.frames,
				t - result.trajectory.front().t, step.particles);
		}
	}
	if (setup.progress) std::fprintf(stderr, "\n");
	result.truncation = reader.truncation();
	result.rejectedOdometry = reader.rejected().odometry;
	result.rejectedGps = reader.rejected().gps;
	result.warnings = reader.warnings();
	for (const auto& w : result.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
	if (result.frames == 0) throw Error(setup.rawlogPath + ": rawlog has no observations");
	if (result.steps == 0)
		throw Error(setup.rawlogPath + ": no GPS fix in the rawlog: the filter cannot be initialised");
	if (semanticOut) semanticOut->close();
	if (framesWithOdometry == 0)
		std::fprintf(stderr, "warning: %s has no odometry: motion is noise only\n", setup.rawlogPath.c_str());

	result.frontEndTime = statsOf(tFront);
	result.filterTime = statsOf(tFilter);
	result.likelihoodTime = statsOf(tLik);
	result.predictionResamplingTime = statsOf(tPred);
	result.meanParticles = sumParticles / static_cast<double>(result.steps);
	result.wallTimeS = msSince(wall0) / 1000.0;

	if (!setup.gtPath.empty()) evaluateAgainstGroundTruth(result, setup.gtPath, map->geometry());

	if (!setup.outDir.empty())
	{
		writeTum(setup.outDir + "/trajectory.tum", result.trajectory,
			{"spf localize: map " + setup.mapPath + ", rawlog " + setup.rawlogPath + ", config " + setup.configPath +
			 ", seed " + std::to_string(setup.seed)});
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
		j["mean_particles"] = result.meanParticles;
		j["max_particles"] = result.maxParticles;
		j["reseedings"] = result.reseedings;
		j["corridor_switches"] = result.corridorSwitches;
		auto timing = [](const TimingStats& s) {
			return nlohmann::ordered_json{{"mean_ms", s.meanMs}, {"p95_ms", s.p95Ms}, {"max_ms", s.maxMs},
				{"total_ms", s.totalMs}};
		};
		j["timing"] = {{"frontend", timing(result.frontEndTime)}, {"filter", timing(result.filterTime)},
			{"likelihood", timing(result.likelihoodTime)},
			{"prediction_resampling", timing(result.predictionResamplingTime)}, {"wall_s", result.wallTimeS}};
		if (result.apeRmse) j["ape_rmse_m"] = *result.apeRmse;
		if (result.corridorCorrect) j["corridor_correct"] = *result.corridorCorrect;
		j["rawlog_integrity"] = {{"frames_read", reader.framesRead()}, {"truncated", result.truncation.has_value()},
			{"rejected_odometry", result.rejectedOdometry}, {"rejected_gps", result.rejectedGps},
			{"warnings", result.warnings}};
		writeFileAtomically(
			setup.outDir + "/summary.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
		if (csv) csv->commit();
	}
	return result;
}

std::string formatRunSummary(const LocalizationRunResult& r)
{
	char buf[1024];
	std::string s;
	std::snprintf(buf, sizeof(buf),
		"frames %zu, filter steps %zu, front-end %s, semantic beams %zu, background beams %zu\n"
		"particles: mean %.0f, max %zu; re-seedings %zu, corridor switches %zu\n"
		"time per step [ms]: front-end %.3f (p95 %.3f), likelihood %.3f (p95 %.3f), prediction+resampling %.3f "
		"(p95 %.3f)\n"
		"wall time %.2f s\n",
		r.frames, r.steps, r.frontEnd.c_str(), r.semanticBeams, r.backgroundBeams, r.meanParticles, r.maxParticles,
		r.reseedings, r.corridorSwitches, r.frontEndTime.meanMs, r.frontEndTime.p95Ms, r.likelihoodTime.meanMs, r.likelihoodTime.p95Ms,
		r.predictionResamplingTime.meanMs, r.predictionResamplingTime.p95Ms, r.wallTimeS);
	s += buf;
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
	return s;
}
}  // namespace spf
