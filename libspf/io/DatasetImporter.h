#pragma once
// Dataset folder -> observation-only MRPT rawlog (+ ground-truth and noisy-GPS TUM files).
// See docs/import.md for the rawlog contents, the timestamp convention and the mask layout.

#include <mrpt/poses/CPose3D.h>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/geo/TrackHeading.h"
#include "libspf/gps/GpsNoise.h"
#include "libspf/io/CameraConfig.h"
#include "libspf/io/DatasetReader.h"

namespace spf
{
/** Synthesised timestamps: t = kSyntheticEpoch + index / rate [s] (never 0, which MRPT
 * reserves for "invalid"). */
constexpr double kSyntheticEpoch = 1.0e9;

struct ImportOptions
{
	std::string datasetDir;
	std::string rawlogPath;
	std::string gtTumPath;	//!< empty: no ground truth file
	std::string noisyGpsTumPath;  //!< empty: no noisy-GPS file
	/** The local frame of the TUM files (the map's georeference). Required for either TUM
	 * file; without one, GPS noise is applied in the tangent plane at the first fix. */
	std::optional<GeoOrigin> origin;
	std::string originSource;  //!< for the summary, e.g. "--origin" or the map file

	GpsNoiseParams gpsNoise;
	std::uint64_t seed = 0;
	double rate = 3.4;	//!< nominal frame rate [Hz] for synthesised timestamps
	std::size_t every = 1;	//!< keep every N-th selected frame
	std::optional<long long> firstIndex, endIndex;	//!< --frames A:B, index in [A, B)
	mrpt::poses::CPose3D lidarPose;	 //!< LiDAR on the robot
	float lidarStdError = 0.03f;  //!< [m]
	/** Added to the odometry heading [rad]: the odometry body frame rotated onto the robot
	 * frame of the LiDAR (pi when the odometry's x axis points backwards). */
	double odomYawOffset = 0;
	/** Measure the offset instead (odomYawCheck: the nearest multiple of 90 deg when the
	 * evidence is clear; the import is refused otherwise). */
	bool odomYawAuto = false;
	CameraConfig camera;
	bool skipBad = false;
	TrackHeadingOptions heading;
	std::ostream* progress = nullptr;  //!< progress lines (stderr), or none
};

struct ImportSummary
{
	std::size_t rows = 0;  //!< data rows in data.csv
	std::size_t validFrames = 0;  //!< rows of data.csv without problems
	std::size_t selected = 0;  //!< valid rows kept by --frames / --every
	std::size_t written = 0;  //!< frames written to the rawlog
	std::size_t scans = 0, odometry = 0, gpsFixes = 0, cameraFrames = 0, colorImages = 0, masks = 0;
	std::size_t observations = 0;
	std::size_t beams = 0, invalidBeams = 0, nonFiniteBeams = 0;  //!< LiDAR beams written
	std::string imageNote;	//!< once-per-import note about (absent) images
	std::vector<FrameProblem> skipped;
	std::string timestampSource;
	GeoOrigin origin;
	std::string originSource;
	std::size_t gtPoses = 0, gtReliableHeadings = 0, noisyGpsPoses = 0;
	// Statistics of the applied GPS noise (horizontal, m).
	double noiseRmsEast = 0, noiseRmsNorth = 0, noiseMedianRadius = 0, noiseMaxRadius = 0;
	std::size_t noiseOutliers = 0;
	double statedSigma = 0;
	/** Median |direction of odometry motion - odometry heading| [deg] over the steps that
	 * moved > 0.2 m (after odomYawOffset): ~0 = drives forwards, ~180 = frame reversed. */
	double odomMotionVsHeadingDeg = 0;
	std::size_t odomMovingSteps = 0;
	double odomYawOffsetDeg = 0;  //!< the offset applied
	std::string odomYawSource;	//!< how it was chosen, for the summary
	bool recordedGps = false;  //!< the fixes are the dataset's recorded ones (gps_* columns)
	std::string noiseDescription;
	double seconds = 0;
};

/** How the odometry's heading relates to its direction of motion, over the whole track. */
struct OdomYawEvidence
{
	std::size_t steps = 0;	//!< moves of at least minStep between a frame and the next one measured
	double nearest90 = 0;  //!< the multiple of 90 deg closest to most of the angles
	double median = 0;	//!< median of (motion direction - heading) near nearest90 [deg]
	double spread = 0;	//!< median |angle - nearest90| [deg]
	bool clear = false;	 //!< steps >= minSteps and spread <= maxSpread
};
struct OdomYawCheckOptions
{
	double minStep = 0.2;  //!< [m] displacement of one measured step
	std::size_t minSteps = 10;  // 2 m of travel
	double maxSpread = 20;	//!< [deg]
};
/** Angles between the odometry's motion and its heading (frames in order, before any
 * offset), the multiple of 90 deg that explains them, and whether the evidence is clear. */
OdomYawEvidence odomYawCheck(const std::vector<DatasetFrame>& frames, const OdomYawCheckOptions& opts = {});

/** Runs the import. Throws spf::Error (file and line) on bad input unless opts.skipBad, in
 * which case bad frames are skipped and listed in the summary; fatal problems (no folder,
 * no data.csv, missing column, no frame left) always throw. */
ImportSummary importDataset(const ImportOptions& opts);

/** The human-readable summary (frames, observations, skipped by reason, timing). */
std::string formatSummary(const ImportSummary& s);
}  // namespace spf
