#pragma once
// The error statistics that make localisation hard, measured on a recording with its ground
// truth (a real traverse with its RTK track, or a simulated one): odometry rotation ratio per
// U-turn and heading drift per metre, translation scale, LiDAR valid beams, returns per
// landmark and the LiDAR detector's recall / precision / match error (the `spf frontend
// eval-lidar` figures), clusters per frame, and the GPS error (RMS, correlation time).
// `spf sim stats` prints them for a real and simulated recordings side by side.

#include <optional>
#include <string>
#include <vector>

#include "libspf/frontend/LidarDetectionEvaluation.h"
#include "libspf/frontend/PlanarScan.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf::sim
{
/** What the statistics read of a recording, one entry per frame, in the map's frame. */
struct StatsRecording
{
	std::string name;
	MapGeometry map;  //!< the surveyed landmarks the LiDAR figures are scored against
	std::vector<double> t, x, y;  //!< frame time [s], ground-truth position [m]
	/** Ground-truth heading [rad] (a TUM's orientation); empty: the heading of the position
	 * track (computeTrackHeading), as for an RTK track. */
	std::vector<double> yaw;
	std::vector<double> odomX, odomY, odomYaw;	//!< odometry pose (its own frame)
	std::vector<char> hasGps;
	std::vector<double> gpsX, gpsY;	 //!< the GPS fix given to the filter, map frame [m]
	/** Scans of the frames the LiDAR figures use (every `stride`-th), else empty. */
	std::vector<std::optional<frontend::PlanarScan>> scans;
	std::size_t size() const { return t.size(); }
};

/** A rawlog (as `spf import` or `spf simulate` write it) with its ground-truth TUM, frames
 * matched by timestamp (1 ms); GPS fixes converted with the map's origin. */
StatsRecording loadRawlogRecording(const std::string& rawlog, const std::string& groundTruthTum,
	const std::string& survey, int scanStride);
/** A dataset folder (data.csv + lidar/): the RTK track is the truth (no GPS figures: the folder
 * has no degraded GPS); time = frame position / frameRate when data.csv has no timestamps. */
StatsRecording loadDatasetRecording(const std::string& dir, const std::string& survey, int scanStride,
	double frameRate = 3.4);

inline frontend::LidarEvaluationOptions alignedLidarEvaluation()
{
	frontend::LidarEvaluationOptions o;
	o.align = true;
	return o;
}

struct RecordingStatsOptions
{
	double turnWindowSeconds = 23.5;  //!< a U-turn window (80 frames at 3.4 Hz)
	double minTurnDeg = 150;  //!< heading change over a window that makes it a U-turn
	/** LiDAR frames: skip frames whose truth heading changes more than this over +-1 m [deg]
	 * (the track heading is no reliable reference there), like eval-lidar. */
	double maxTurnDeg = 10;
	double minTrackStep = 1.0;	//!< [m] the track chord on each side of a frame
	/** Heading drift between U-turns: stretches at least minStretch long [m], headings of
	 * both tracks as the direction of chords driftChord m long inside the stretch. */
	double minStretch = 8.0, driftChord = 4.0;
	/** Its random walk: stretches at least walkMinStretch long [m], headings over chords of
	 * walkChord m of the whole track (TrackHeadingOptions::window) within walkChordMaxGap s. */
	double walkMinStretch = 3.0, walkChord = 6.0, walkChordMaxGap = 15.0;
	/** The LiDAR figures with each frame's reference pose aligned to the survey (default: they
	 * then measure the scanner, not the ground truth's own error). */
	frontend::LidarEvaluationOptions lidar = alignedLidarEvaluation();
	frontend::TLidarLandmarkDetectorOptions detector;
};

struct TurnStat
{
	std::size_t begin = 0, end = 0;	 //!< frame window
	double truthDeg = 0, odomDeg = 0;  //!< heading change over it (ground-truth track, odometry)
	double ratio() const { return truthDeg != 0 ? odomDeg / truthDeg : 0.0; }
};

/** A stretch between U-turns and its heading drift. */
struct StretchStat
{
	std::size_t begin = 0, end = 0;	 //!< frames
	double lengthM = 0;	 //!< along the ground truth
	double spanM = 0;  //!< between the first and last chord's middle
	double driftDegPerM = 0;  //!< least-squares slope of the odometry's heading error
};

/** One statistic: its key (JSON), a label, the unit, the value (nullopt: not measurable here). */
struct StatValue
{
	std::string key, label, unit;
	std::optional<double> value;
};

struct RecordingStats
{
	std::vector<TurnStat> turns;
	std::vector<StretchStat> stretches;
	frontend::LidarEvaluationTotals lidar;
	std::vector<StatValue> values;	//!< the statistics in a fixed order
	const StatValue* find(const std::string& key) const;
};

/** Measures every statistic. Throws spf::Error for a recording with fewer than 2 frames. */
RecordingStats computeRecordingStats(const StatsRecording& rec, const RecordingStatsOptions& opts = {});

/** U-turns of a heading track (unwrapped, rad): greedy windows of `window` frames with the
 * largest heading change above minTurn, centred on the turn's half-way heading, not
 * overlapping. Sorted by time. */
std::vector<std::pair<std::size_t, std::size_t>> findTurns(
	const std::vector<double>& unwrappedHeading, std::size_t window, double minTurnRad);

/** Correlation time of error series sampled every dt seconds (e.g. east and north): the lag at
 * which their mean autocorrelation
 * (each series's mean removed) falls below 1/e of its lag-1 value, so that white noise on
 * top of a correlated bias does not shorten it [s]; nullopt when it never does within a
 * quarter of the series. */
std::optional<double> correlationTime(const std::vector<std::vector<double>>& series, double dt);
}  // namespace spf::sim
