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
	std::string noiseDescription;
	double seconds = 0;
};

/** Runs the import. Throws spf::Error (file and line) on bad input unless opts.skipBad, in
 * which case bad frames are skipped and listed in the summary; fatal problems (no folder,
 * no data.csv, missing column, no frame left) always throw. */
ImportSummary importDataset(const ImportOptions& opts);

/** The human-readable summary (frames, observations, skipped by reason, timing). */
std::string formatSummary(const ImportSummary& s);
}  // namespace spf
