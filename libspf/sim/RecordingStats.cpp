#include "libspf/sim/RecordingStats.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "libspf/core/Error.h"
#include "libspf/eval/ErrorStatistics.h"
#include "libspf/geo/TrackHeading.h"
#include "libspf/io/DatasetReader.h"
#include "libspf/io/LidarCsv.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "libspf/obs/GpsFix.h"

namespace spf::sim
{
namespace
{
constexpr double kDeg = M_PI / 180.0;

std::vector<double> unwrap(const std::vector<double>& a)
{
	std::vector<double> out;
	out.reserve(a.size());
	for (double v : a) out.push_back(out.empty() ? v : out.back() + std::remainder(v - out.back(), 2 * M_PI));
	return out;
}

/** The sums of a least-squares line through (x, y): slope = sxy / sxx. */
struct LineFit
{
	double sxy = 0, sxx = 0;
};
LineFit leastSquares(const std::vector<double>& x, const std::vector<double>& y)
{
	LineFit f;
	if (x.empty()) return f;
	double mx = 0, my = 0;
	for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
	mx /= double(x.size()), my /= double(x.size());
	for (std::size_t i = 0; i < x.size(); ++i) f.sxy += (x[i] - mx) * (y[i] - my), f.sxx += (x[i] - mx) * (x[i] - mx);
	return f;
}

double median(std::vector<double> v)
{
	std::sort(v.begin(), v.end());
	const std::size_t n = v.size();
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

StatsRecording loadRawlogRecording(
	const std::string& rawlog, const std::string& gtPath, const std::string& survey, int stride)
{
	if (stride < 1) throw Error("stats: the scan stride must be >= 1");
	StatsRecording rec;
	rec.name = rawlog;
	rec.map = buildMapFromSurvey(survey, SurveyConfig{});
	const std::vector<TumPose> gt = readTum(gtPath);
	std::map<long long, std::size_t> byMs;	// ground truth by timestamp [ms]
	for (std::size_t i = 0; i < gt.size(); ++i) byMs[std::llround(gt[i].t * 1000)] = i;
	RawlogFrameReader reader(rawlog);
	RawlogFrame f;
	while (reader.next(f))
	{
		const auto it = byMs.find(std::llround(f.stamp() * 1000));
		if (it == byMs.end() || !f.odometry) continue;
		const TumPose& p = gt[it->second];
		rec.t.push_back(p.t);
		rec.x.push_back(p.x);
		rec.y.push_back(p.y);
		rec.yaw.push_back(p.yaw());
		rec.odomX.push_back(f.odometry->odometry.x());
		rec.odomY.push_back(f.odometry->odometry.y());
		rec.odomYaw.push_back(f.odometry->odometry.phi());
		std::optional<GpsFix> fix;
		if (f.gps) fix = readGpsFix(*f.gps, 1.0);
		rec.hasGps.push_back(fix ? 1 : 0);
		const auto e = fix ? rec.map.origin.toLocal(fix->position) : mrpt::math::TPoint3D{};
		rec.gpsX.push_back(e.x);
		rec.gpsY.push_back(e.y);
		const bool keep = f.scan && (rec.scans.size() % std::size_t(stride)) == 0;
		rec.scans.push_back(keep ? std::optional<frontend::PlanarScan>(frontend::toPlanarScan(*f.scan)) : std::nullopt);
	}
	if (rec.size() < 2)
		throw Error(rawlog + ": fewer than 2 frames with odometry match a pose of " + gtPath + " (by timestamp)");
	return rec;
}

StatsRecording loadDatasetRecording(const std::string& dir, const std::string& survey, int stride, double frameRate)
{
	if (stride < 1) throw Error("stats: the scan stride must be >= 1");
	StatsRecording rec;
	rec.name = dir;
	rec.map = buildMapFromSurvey(survey, SurveyConfig{});
	const DatasetReader dataset(dir, true);
	const auto& frames = dataset.frames();
	for (std::size_t i = 0; i < frames.size(); ++i)
	{
		const auto& f = frames[i];
		const auto p = rec.map.origin.toLocal(f.rtk);
		rec.t.push_back(f.timestamp ? *f.timestamp : double(i) / frameRate);
		rec.x.push_back(p.x);
		rec.y.push_back(p.y);
		rec.odomX.push_back(f.odomX);
		rec.odomY.push_back(f.odomY);
		rec.odomYaw.push_back(f.odomYaw());
		rec.hasGps.push_back(0);
		rec.gpsX.push_back(0);
		rec.gpsY.push_back(0);
		rec.scans.push_back(i % std::size_t(stride) == 0
				? std::optional<frontend::PlanarScan>(frontend::toPlanarScan(readLidarCsv(f.lidarPath)))
				: std::nullopt);
	}
	if (rec.size() < 2) throw Error(dir + ": fewer than 2 frames");
	return rec;
}

std::vector<std::pair<std::size_t, std::size_t>> findTurns(
	const std::vector<double>& h, std::size_t window, double minTurn)
{
	std::vector<std::pair<std::size_t, std::size_t>> turns;
	const std::size_t n = h.size();
	if (window < 2 || n <= window) return turns;
	std::vector<char> used(n, 0);
	std::vector<std::size_t> usedBefore(n + 1, 0);	// prefix counts of used frames
	for (;;)
	{
		for (std::size_t i = 0; i < n; ++i) usedBefore[i + 1] = usedBefore[i] + used[i];
		double best = 0;
		std::size_t bi = 0;
		for (std::size_t i = 0; i + window < n; ++i)
		{
			if (usedBefore[i + window + 1] != usedBefore[i]) continue;	// overlaps a turn found before
			const double d = std::abs(h[i + window] - h[i]);
			if (d > best) best = d, bi = i;
		}
		if (best < minTurn) break;
		// Centre the window on the frame where half of the turn is done.
		const double half = 0.5 * (h[bi] + h[bi + window]);
		std::size_t c = bi;
		while (c < bi + window && (h[c] - half) * (h[bi + window] - h[bi]) < 0) ++c;
		const std::size_t b = c >= window / 2 ? c - window / 2 : 0, e = std::min(n - 1, b + window);
		turns.emplace_back(b, e);
		for (std::size_t k = b; k <= e; ++k) used[k] = 1;
	}
	std::sort(turns.begin(), turns.end());
	return turns;
}

std::optional<double> correlationTime(const std::vector<std::vector<double>>& series, double dt)
{
	std::vector<std::vector<double>> centred;
	std::size_t n = 0;
	for (const auto& s : series)
	{
		if (s.size() < 8) continue;
		double m = 0;
		for (double v : s) m += v;
		m /= double(s.size());
		auto c = s;
		for (double& v : c) v -= m;
		n = n ? std::min(n, c.size()) : c.size();
		centred.push_back(std::move(c));
	}
	if (centred.empty()) return std::nullopt;
	const auto rho = [&](std::size_t lag) {
		double r = 0;
		for (const auto& c : centred) r += eval::autocorrelation(c, lag);
		return r / double(centred.size());
	};
	const double r1 = rho(1);
	if (!(r1 > 0)) return std::nullopt;
	double prev = r1;
	for (std::size_t lag = 2; lag <= n / 4; ++lag)
	{
		const double r = rho(lag);
		if (r < r1 / M_E)  // interpolate the crossing between lag-1 and lag
		{
			const double f = (prev - r1 / M_E) / (prev - r);
			return (double(lag - 1) + f - 1.0) * dt;	// lags counted from lag 1
		}
		prev = r;
	}
	return std::nullopt;
}

const StatValue* RecordingStats::find(const std::string& key) const
{
	for (const auto& v : values)
		if (v.key == key) return &v;
	return nullptr;
}

namespace
{
using FrameSpan = std::pair<std::size_t, std::size_t>;	// first and last frame, both included

std::optional<double> valueIf(bool ok, double v) { return ok ? std::optional<double>(v) : std::nullopt; }

double medianInterval(const std::vector<double>& t)
{
	std::vector<double> dts;
	for (std::size_t i = 1; i < t.size(); ++i) dts.push_back(t[i] - t[i - 1]);
	return std::max(1e-6, median(dts));
}

/** Distance travelled along the track up to each frame [m]. */
std::vector<double> distanceAlong(const std::vector<double>& x, const std::vector<double>& y)
{
	double len = 0;
	std::vector<double> along(x.size(), 0.0);
	for (std::size_t i = 1; i < x.size(); ++i)
	{
		len += std::hypot(x[i] - x[i - 1], y[i] - y[i - 1]);
		along[i] = len;
	}
	return along;
}

/** The stretches: runs of frames outside the U-turn windows. */
std::vector<FrameSpan> runsOutside(const std::vector<char>& inTurn)
{
	std::vector<FrameSpan> stretches;
	for (std::size_t a = 0; a < inTurn.size(); ++a)
		if (!inTurn[a])
		{
			std::size_t b = a;
			while (b + 1 < inTurn.size() && !inTurn[b + 1]) ++b;
			stretches.emplace_back(a, b);
			a = b;
		}
	return stretches;
}

/** The U-turns of the truth's heading th (with the odometry's oh over the same windows),
 * appended to `turns` and their frames marked in inTurn; returns their ratios. */
std::vector<double> measureTurns(const std::vector<double>& th, const std::vector<double>& oh, double dt,
	const RecordingStatsOptions& opts, std::vector<TurnStat>& turns, std::vector<char>& inTurn)
{
	const auto window = std::size_t(std::lround(opts.turnWindowSeconds / dt));
	std::vector<double> ratios;
	for (const auto& [b, e] : findTurns(th, window, opts.minTurnDeg * kDeg))
	{
		TurnStat t{b, e, (th[e] - th[b]) / kDeg, (oh[e] - oh[b]) / kDeg};
		turns.push_back(t);
		ratios.push_back(t.ratio());
		for (std::size_t k = b; k <= e; ++k) inTurn[k] = 1;
	}
	return ratios;
}

/** Heading drift: per stretch between U-turns (at least minStretch long), the least-squares
 * slope over distance of the odometry's heading error, beyond what the turn ratio makes of
 * the truth's heading changes (the stretches still bend by +-10 degrees). The headings are
 * the directions of motion of the two tracks over the same chords, driftChord m long,
 * inside the stretch (never reaching into a turn), each placed at its chord's middle: an
 * RTK track's per-frame heading jitters by +-10 degrees where its fixes update
 * irregularly, which at a stretch's two ends alone would be the whole figure. The figure
 * is the stretches' pooled slope (the sums of the per-stretch regressions: a stretch
 * counts by the spread of its chord positions); each stretch measured is appended to
 * `measured`. */
LineFit headingDrift(const StatsRecording& rec, const std::vector<double>& along,
	const std::vector<FrameSpan>& stretches, double turnRatio, const RecordingStatsOptions& opts,
	std::vector<StretchStat>& measured)
{
	LineFit pooled;
	for (const auto& [a, b] : stretches)
	{
		if (along[b] - along[a] < opts.minStretch) continue;
		std::vector<double> s, e;
		double oc0 = 0, tc0 = 0;
		for (std::size_t i = a, l = a; i <= b; ++i)
		{
			while (l <= b && along[l] - along[i] < opts.driftChord) ++l;
			if (l > b) break;
			const double oc = std::atan2(rec.odomY[l] - rec.odomY[i], rec.odomX[l] - rec.odomX[i]),
						 tc = std::atan2(rec.y[l] - rec.y[i], rec.x[l] - rec.x[i]);
			if (e.empty()) oc0 = oc, tc0 = tc;
			// Heading changes since the stretch's first chord (well below 180 degrees).
			s.push_back(0.5 * (along[i] + along[l]) - along[a]);
			e.push_back((std::remainder(oc - oc0, 2 * M_PI) - turnRatio * std::remainder(tc - tc0, 2 * M_PI)) / kDeg);
		}
		const LineFit fit = leastSquares(s, e);
		if (fit.sxx <= 0) continue;
		measured.push_back({a, b, along[b] - along[a], s.back() - s.front(), fit.sxy / fit.sxx});
		pooled.sxy += fit.sxy, pooled.sxx += fit.sxx;
	}
	return pooled;
}

/** The random walk of the odometry's heading between U-turns, from the scatter of the
 * stretches' drifts, with smoother headings: both tracks' directions over walkChord-m
 * chords of the whole track (computeTrackHeading; near a stretch's ends they reach into the
 * turns, which shifts a stretch's slope, but alike on a real and a simulated traverse of
 * one route). Over a stretch of length L a random walk of sigma deg/sqrt(m) gives the
 * least-squares slope a variance of 6 sigma^2 / (5 L): each stretch's deviation from their
 * length-weighted mean, times sqrt(5 L / 6), is a draw of sigma; their RMS. (On a real
 * track the ground truth's own heading error adds to it: an upper bound.) */
std::optional<double> headingWalk(const StatsRecording& rec, const std::vector<double>& along,
	const std::vector<FrameSpan>& stretches, double turnRatio, const RecordingStatsOptions& opts)
{
	TrackHeadingOptions chord;
	chord.window = opts.walkChord;
	chord.maxGap = opts.walkChordMaxGap;
	const std::vector<double> tcw = unwrap(computeTrackHeading(rec.t, rec.x, rec.y, chord).yaw),
							  ocw = unwrap(computeTrackHeading(rec.t, rec.odomX, rec.odomY, chord).yaw);
	std::vector<std::pair<double, double>> walkSlopes;	// (length, slope)
	double walkMean = 0, walkLen = 0;
	for (const auto& [a, b] : stretches)
	{
		const double L = along[b] - along[a];
		if (L < opts.walkMinStretch) continue;
		std::vector<double> s, e;
		for (std::size_t i = a; i <= b; ++i)
		{
			s.push_back(along[i] - along[a]);
			e.push_back(((ocw[i] - ocw[a]) - turnRatio * (tcw[i] - tcw[a])) / kDeg);
		}
		const LineFit fit = leastSquares(s, e);
		if (fit.sxx <= 0) continue;
		walkSlopes.emplace_back(L, fit.sxy / fit.sxx);
		walkMean += L * walkSlopes.back().second, walkLen += L;
	}
	double walk2 = 0;
	for (const auto& [L, slope] : walkSlopes) walk2 += (slope - walkMean / walkLen) * (slope - walkMean / walkLen) * 5 * L / 6;
	return valueIf(walkSlopes.size() >= 3, std::sqrt(walk2 / double(std::max<std::size_t>(1, walkSlopes.size()))));
}

/** Distance scale from the stretches' net displacements: summed |step| lengths of an RTK
 * track grow with its jitter (rh_run1: 267.1 m of track against 264.9 m of odometry, while
 * in every row the odometry reports 1.05 m per metre driven). */
std::optional<double> translationScale(const StatsRecording& rec, const std::vector<double>& along,
	const std::vector<FrameSpan>& stretches, const RecordingStatsOptions& opts)
{
	double stretchTruth = 0, stretchOdom = 0;
	for (const auto& [a, b] : stretches)
	{
		if (along[b] - along[a] < opts.minStretch) continue;
		stretchTruth += std::hypot(rec.x[b] - rec.x[a], rec.y[b] - rec.y[a]);
		stretchOdom += std::hypot(rec.odomX[b] - rec.odomX[a], rec.odomY[b] - rec.odomY[a]);
	}
	return valueIf(stretchTruth > 0, stretchOdom / std::max(stretchTruth, 1e-9));
}

/** The odometry's figures: U-turn ratios, drift and random walk between them, scale. */
void addOdometryStats(const StatsRecording& rec, const std::vector<double>& th, const std::vector<double>& oh,
	double dt, const RecordingStatsOptions& opts, RecordingStats& out)
{
	const std::size_t n = rec.size();
	std::vector<char> inTurn(n, 0);
	const std::vector<double> ratios = measureTurns(th, oh, dt, opts, out.turns, inTurn);
	const double turnRatio = ratios.empty() ? 1.0 : median(ratios);
	const std::vector<double> along = distanceAlong(rec.x, rec.y);
	const std::vector<FrameSpan> stretches = runsOutside(inTurn);
	const LineFit drift = headingDrift(rec, along, stretches, turnRatio, opts, out.stretches);
	auto& v = out.values;
	v.push_back({"turns", "U-turns found", "", double(out.turns.size())});
	v.push_back({"turn_ratio_median", "odometry / true heading change per U-turn, median", "",
		valueIf(!ratios.empty(), ratios.empty() ? 0 : median(ratios))});
	v.push_back({"turn_ratio_min", "  ... smallest", "",
		valueIf(!ratios.empty(), ratios.empty() ? 0 : *std::min_element(ratios.begin(), ratios.end()))});
	v.push_back({"turn_ratio_max", "  ... largest", "",
		valueIf(!ratios.empty(), ratios.empty() ? 0 : *std::max_element(ratios.begin(), ratios.end()))});
	v.push_back({"heading_drift_deg_per_m", "odometry heading drift between U-turns (beyond the turn ratio)", "deg/m",
		valueIf(drift.sxx > 0, drift.sxy / std::max(drift.sxx, 1e-12))});
	v.push_back({"heading_walk_deg_per_sqrt_m", "odometry heading random walk between U-turns (scatter of the stretches' drift)",
		"deg/sqrt(m)", headingWalk(rec, along, stretches, turnRatio, opts)});
	v.push_back({"heading_error_end_deg", "odometry heading error at the end", "deg",
		((oh[n - 1] - oh[0]) - (th[n - 1] - th[0])) / kDeg});
	v.push_back({"translation_scale", "odometry / true net displacement over the stretches between U-turns", "",
		translationScale(rec, along, stretches, opts)});
}

/** The LiDAR figures on frames with a reliable track heading, not turning. The detector runs
 * without its row filter (row spacing not taken from the map): with it the simulated
 * clutter, off the row lines, is filtered more than rh_run1's (docs/simulator.md). */
void addLidarStats(const StatsRecording& rec, const TrackHeading& track, const std::vector<double>& th,
	const RecordingStatsOptions& opts, RecordingStats& out)
{
	const std::size_t n = rec.size();
	const frontend::LidarLandmarkDetector detector(opts.detector);
	const frontend::LidarDetectionEvaluator evaluator(rec.map, detector, opts.lidar);
	frontend::LidarFrameEvaluation fe;
	for (std::size_t i = 0; i < n; ++i)
	{
		if (!rec.scans[i] || !track.reliable[i]) continue;
		std::size_t j = i, l = i;
		while (j > 0 && std::hypot(rec.x[i] - rec.x[j], rec.y[i] - rec.y[j]) < opts.minTrackStep) --j;
		while (l + 1 < n && std::hypot(rec.x[l] - rec.x[i], rec.y[l] - rec.y[i]) < opts.minTrackStep) ++l;
		if (std::abs(th[l] - th[j]) > opts.maxTurnDeg * kDeg) continue;
		const auto& scan = *rec.scans[i];
		const double c = std::cos(track.yaw[i]), s = std::sin(track.yaw[i]);
		const auto& m = scan.sensorPose;
		if (!evaluator.evaluate(scan, rec.x[i] + c * m.x() - s * m.y(), rec.y[i] + s * m.x() + c * m.y(),
				track.yaw[i] + m.yaw(), fe))
		{
			out.lidar.addUnaligned(fe);
			continue;
		}
		out.lidar.add(fe);
	}
	const auto& L = out.lidar;
	const bool haveLidar = L.frames > 0;
	const double frames = std::max(1, L.frames);
	auto& v = out.values;
	v.push_back({"lidar_frames", "LiDAR frames evaluated", "", double(L.frames)});
	v.push_back({"valid_beam_fraction", "valid LiDAR beams", "", valueIf(haveLidar, double(L.validBeams) / std::max(1L, L.beams))});
	v.push_back({"observable_fraction", "in-range landmarks with >= 2 returns within 0.12 m", "",
		valueIf(haveLidar, L.observableFraction())});
	v.push_back({"recall", "detector recall, all in range", "", valueIf(haveLidar, L.all.recall())});
	v.push_back({"precision", "detector precision", "", valueIf(haveLidar, L.unoccluded.precision())});
	v.push_back({"match_error_m", "detector mean match error", "m", valueIf(haveLidar, L.unoccluded.meanMatchError())});
	v.push_back({"on_wall_fraction", "detections within 0.30 m of a semantic wall", "",
		valueIf(L.detections > 0, double(L.onWall) / std::max(1L, L.detections))});
	v.push_back({"clusters_per_frame", "scan clusters per frame (detector segmentation)", "",
		valueIf(haveLidar, L.clusters.clusters / frames)});
	v.push_back({"false_detections_per_frame", "clutter detections per frame (no landmark within the gate)", "",
		valueIf(haveLidar, L.unoccluded.falsePositives / frames)});
}

/** The GPS error against the truth: RMS and correlation time (from 8 fixes on). */
void addGpsStats(const StatsRecording& rec, double dt, std::vector<StatValue>& v)
{
	const std::size_t n = rec.size();
	std::vector<double> ex, ey, err2;
	for (std::size_t i = 0; i < n; ++i)
		if (rec.hasGps[i])
		{
			ex.push_back(rec.gpsX[i] - rec.x[i]);
			ey.push_back(rec.gpsY[i] - rec.y[i]);
			err2.push_back(ex.back() * ex.back() + ey.back() * ey.back());
		}
	double ms = 0;
	for (double e : err2) ms += e;
	const bool haveGps = err2.size() >= 8;
	v.push_back({"gps_rms_m", "GPS horizontal error RMS", "m", valueIf(haveGps, haveGps ? std::sqrt(ms / double(err2.size())) : 0)});
	std::optional<double> tau;
	if (haveGps) tau = correlationTime({ex, ey}, dt * double(n) / double(err2.size()));
	v.push_back({"gps_correlation_s", "GPS error correlation time (1/e of lag-1)", "s", tau});
}
}  // namespace

RecordingStats computeRecordingStats(const StatsRecording& rec, const RecordingStatsOptions& opts)
{
	const std::size_t n = rec.size();
	if (n < 2) throw Error(rec.name + ": fewer than 2 frames");
	RecordingStats out;
	TrackHeading track = computeTrackHeading(rec.t, rec.x, rec.y);
	if (rec.yaw.size() == n) track.yaw = rec.yaw;  // the ground truth's own heading
	const std::vector<double> th = unwrap(track.yaw), oh = unwrap(rec.odomYaw);
	const double dt = medianInterval(rec.t);
	addOdometryStats(rec, th, oh, dt, opts, out);
	addLidarStats(rec, track, th, opts, out);
	addGpsStats(rec, dt, out.values);
	return out;
}
}  // namespace spf::sim
