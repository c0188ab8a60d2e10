#pragma once
// One localisation run from files to files: what `spf localize` does, as a library call so
// that tests and benchmarks run exactly the same code. The Localizer steps frame by frame;
// the outputs (trajectory, steps.csv, semantic rawlog for the stock app, summary) are sinks
// fed by the loop, and `--smooth` adds the smoothed trajectory from the filter's ancestry.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "libspf/io/TumTrajectory.h"

namespace spf
{
struct LocalizationRunSetup
{
	std::string mapPath, rawlogPath, configPath;
	std::string outDir;	 //!< trajectory.tum, steps.csv, summary.json; empty: write nothing
	std::string gtPath;	 //!< optional ground truth TUM for the APE
	std::uint64_t seed = 1;
	std::size_t maxFrames = 0;	//!< 0: all
	bool progress = false;	//!< progress line on stderr
	bool strict = false;  //!< a truncated rawlog is an error (otherwise a warning)
	/** Also keep the particles' ancestry and write the smoothed trajectory
	 * (trajectory_smoothed.tum): every step estimated with the later observations. */
	bool smooth = false;
	/** Optional: also write the semantic scans (with their GPS fixes) and the odometry
	 * increments (corrected by the filter's rotation scale) as an action/sensory-frame
	 * rawlog, the input of the stock pf-localization. */
	std::string semanticRawlogPath;
	/** Optional, with semanticRawlogPath: the ini for the stock pf-localization app. */
	std::string stockAppIniPath;
};

struct TimingStats
{
	double meanMs = 0, p95Ms = 0, maxMs = 0, totalMs = 0;
};

struct LocalizationRunResult
{
	std::size_t frames = 0, steps = 0;
	std::vector<TumPose> trajectory;
	std::vector<TumPose> smoothedTrajectory;  //!< empty without setup.smooth
	std::string frontEnd;
	double wallTimeS = 0, smoothWallTimeS = 0;
	/** The process's peak resident memory at the end of the run [MB], and (with setup.smooth)
	 * what the particles' ancestry held at the end [MB]. */
	double maxRssMb = 0, smootherMb = 0;
	TimingStats frontEndTime, filterTime, likelihoodTime, predictionResamplingTime;
	double meanParticles = 0;
	std::size_t maxParticles = 0;
	std::size_t resamplings = 0, gpsOutliers = 0;
	std::size_t movesAcrossRows = 0, turnsRound = 0;	//!< whole-set moves on the GPS evidence
	double finalRotationScale = 1, finalRotationScaleStd = 0;
	double finalTranslationScale = 1, finalTranslationScaleStd = 0;
	std::size_t semanticBeams = 0, backgroundBeams = 0;
	std::size_t freeBeams = 0;	//!< free-space beams (no return within range) over all steps
	std::optional<double> apeRmse;	//!< translation RMSE vs --gt, evo's definition (no alignment)
	std::optional<double> corridorCorrect;	//!< share of in-row poses in the right corridor (needs --gt)
	std::optional<double> smoothedApeRmse, smoothedCorridorCorrect;
	std::optional<std::string> truncation;	//!< where a truncated rawlog stopped
	std::size_t rejectedOdometry = 0, rejectedGps = 0;	//!< observations dropped for invalid values
	std::vector<std::string> warnings;	//!< also printed to stderr
	/** Frames with a camera observation, and those of them whose mask file was not found (the
	 * camera front end's PNG source): they ran without camera landmarks. */
	std::size_t cameraFrames = 0, framesWithoutMasks = 0;
};

/** Runs the localiser. Throws spf::Error for unreadable/malformed inputs or configs. */
LocalizationRunResult runLocalization(const LocalizationRunSetup& setup);

/** A few lines for the terminal. */
std::string formatRunSummary(const LocalizationRunResult& r);
}  // namespace spf
