// `spf frontend ...`: tools around the semantic front-end.
//   eval-lidar  recall / precision of the LiDAR landmark detector on a recorded traverse in the
//               Riseholme dataset layout (data.csv + lidar/*.csv), against an RTK-surveyed map,
//               with the RTK position and the heading of the RTK track as the reference pose.

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <mrpt/poses/CPose2D.h>

#include <cmath>
#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>

#include "CommandRegistry.h"
#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
#include "libspf/frontend/LidarDetectionEvaluation.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/DatasetReader.h"
#include "libspf/io/LidarCsv.h"
#include "libspf/map/SurveyMapBuilder.h"

namespace
{
using namespace spf;
using namespace spf::frontend;

struct EvalArgs
{
	std::string dataset, survey, surveyConfig, config, csv, detCsv;
	int stride = 1;
	double gate = 0.3, minTrackStep = 1.0, lidarForward = 0, lidarLeft = 0, lidarYawDeg = 0, maxTurnDeg = 10;
	double rtkDelayFrames = 0;	// the scan of frame i was taken at the RTK time of frame i + delay
	long firstIndex = -1, lastIndex = -1;
	std::vector<double> surveyShift{0, 0};	// the survey's offset from the RTK frame (east, north) [m]
	double occluderRadius = 0.06, wallGate = 0.3, surveyMargin = 0.5;
	bool align = false;
	long plotFrame = -1;
	std::string plotPath;
};

// Top view of one frame in the sensor frame (x up, y left): returns grey, reference trunks
// green, poles blue (hollow = occluded), detections red.
void plotFrame(const std::string& path, const PlanarScan& scan, const std::vector<BevLandmark>& det,
	const std::vector<ReferenceLandmark>& ref, double extent)
{
	const int px = 900;
	const double scale = px / (2 * extent);
	cv::Mat img(px, px, CV_8UC3, cv::Scalar(255, 255, 255));
	auto toPx = [&](double x, double y) { return cv::Point(int(px / 2 - y * scale), int(px / 2 - x * scale)); };
	for (int r = 1; r <= int(extent); ++r) cv::circle(img, toPx(0, 0), int(r * scale), cv::Scalar(230, 230, 230), 1);
	for (std::size_t i = 0; i < scan.size(); ++i)
		if (scan.valid[i] && scan.ranges[i] < extent * 1.5)
			cv::circle(img, toPx(scan.ranges[i] * std::cos(scan.angles[i]), scan.ranges[i] * std::sin(scan.angles[i])),
				1, cv::Scalar(90, 90, 90), cv::FILLED);
	for (const auto& r : ref)
		cv::circle(img, toPx(r.x, r.y), int(0.05 * scale),
			r.cls == LandmarkClass::Pole ? cv::Scalar(255, 0, 0) : cv::Scalar(0, 160, 0), r.counted ? 2 : 1);
	for (const auto& d : det)
	{
		const auto c = toPx(d.x, d.y);
		cv::drawMarker(img, c, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 10, 1);
	}
	cv::arrowedLine(img, toPx(0, 0), toPx(0.5, 0), cv::Scalar(0, 0, 0), 2);
	if (!cv::imwrite(path, img)) throw Error(path + ": cannot write image");
}

// What eval-lidar accumulates over the frames.
struct EvalTotals
{
	DetectionScore all, visible, observable;
	LidarDetectionStats clusters;
	long onWall = 0, detections = 0;
	long outsideFalse = 0;	// false positives outside the surveyed area (not judged there)
	int used = 0, skipped = 0, unaligned = 0;
	// Per surveyed landmark and direction of travel: the sums of the matched detections' world
	// offsets (dx, dy) and their count.
	std::vector<std::array<std::array<double, 3>, 2>> residuals;
};

void addClusterStats(LidarDetectionStats& sum, const LidarDetectionStats& st)
{
	sum.clusters += st.clusters, sum.tooFew += st.tooFew, sum.tooLarge += st.tooLarge,
		sum.notIsolated += st.notIsolated, sum.badFit += st.badFit, sum.merged += st.merged, sum.offRow += st.offRow,
		sum.kept += st.kept;
}

// Distance of a world point to the nearest semantic wall of the map.
double distanceToWalls(const MapGeometry& map, double wx, double wy)
{
	double best = 1e9;
	for (const auto& w : map.walls)
	{
		const double ex = w.x1 - w.x0, ey = w.y1 - w.y0, len2 = ex * ex + ey * ey;
		const double t = len2 > 0 ? std::clamp(((wx - w.x0) * ex + (wy - w.y0) * ey) / len2, 0.0, 1.0) : 0.0;
		best = std::min(best, std::hypot(wx - w.x0 - t * ex, wy - w.y0 - t * ey));
	}
	return best;
}

void printEvalReport(const EvalArgs& a, const TLidarLandmarkDetectorOptions& opts, const EvalTotals& t)
{
	const double maxR = opts.maxRange;
	const DetectionScore &all = t.all, &visible = t.visible, &observable = t.observable;
	const LidarDetectionStats& clusterStats = t.clusters;
	auto pct = [](double v) { return 100.0 * v; };
	std::printf("frames evaluated: %d (skipped %d: stationary or turning, no reliable track heading)\n", t.used, t.skipped);
	if (a.align) std::printf("reference pose aligned per frame to the surveyed landmarks (%d frames could not be aligned, left out)\n", t.unaligned);
	std::printf("match gate %.2f m, landmarks in [%.2f, %.2f] m of the sensor\n", a.gate, opts.minRange + 0.1, maxR - 0.1);
	std::printf("all in range : recall %.1f %% (%d / %d), trunks %.1f %%, poles %.1f %%\n", pct(all.recall()),
		all.truePositives, all.truePositives + all.falseNegatives, pct(all.classRecall(LandmarkClass::Trunk)),
		pct(all.classRecall(LandmarkClass::Pole)));
	std::printf("unoccluded   : recall %.1f %% (%d / %d), trunks %.1f %%, poles %.1f %%\n", pct(visible.recall()),
		visible.truePositives, visible.truePositives + visible.falseNegatives,
		pct(visible.classRecall(LandmarkClass::Trunk)), pct(visible.classRecall(LandmarkClass::Pole)));
	std::printf("observable   : recall %.1f %% (%d / %d), trunks %.1f %%, poles %.1f %% (>= 2 returns within 0.12 m)\n",
		pct(observable.recall()), observable.truePositives, observable.truePositives + observable.falseNegatives,
		pct(observable.classRecall(LandmarkClass::Trunk)), pct(observable.classRecall(LandmarkClass::Pole)));
	std::printf("precision    : %.1f %% (%d false of %d detections), mean match error %.3f m\n",
		pct(visible.precision()), visible.falsePositives, visible.truePositives + visible.falsePositives,
		visible.meanMatchError());
	{
		const int tp = visible.truePositives, fpIn = visible.falsePositives - int(t.outsideFalse);
		std::printf("precision in the surveyed area: %.1f %% (%d false of %d detections; not judged: %ld false positives "
					"more than %.2f m outside the survey's hull)\n",
			tp + fpIn ? pct(double(tp) / (tp + fpIn)) : 0.0, fpIn, tp + fpIn, t.outsideFalse, a.surveyMargin);
	}
	std::printf("match error on the observable landmarks: mean %.3f m (%d matches)\n", observable.meanMatchError(),
		observable.truePositives);
	std::printf("on the map's walls: %.1f %% of detections within %.2f m of a semantic wall (%ld / %ld)\n",
		t.detections ? 100.0 * t.onWall / t.detections : 0.0, a.wallGate, t.onWall, t.detections);
	std::printf("clusters: %d, kept %d; rejected: too few points %d, too large %d, not isolated %d, bad fit %d; merged %d; "
				"off the rows %d\n",
		clusterStats.clusters, clusterStats.kept, clusterStats.tooFew, clusterStats.tooLarge, clusterStats.notIsolated,
		clusterStats.badFit, clusterStats.merged, clusterStats.offRow);
	{
		// Per-landmark mean offset of the detections (both directions of travel seen at least
		// 5 times each): the mean over both directions is the survey's own error at that landmark.
		std::vector<double> common, half;
		double se = 0, sn = 0;
		for (const auto& r : t.residuals)
		{
			if (r[0][2] < 5 || r[1][2] < 5) continue;
			const double ax = r[0][0] / r[0][2], ay = r[0][1] / r[0][2], bx = r[1][0] / r[1][2], by = r[1][1] / r[1][2];
			common.push_back(std::hypot(0.5 * (ax + bx), 0.5 * (ay + by)));
			half.push_back(0.5 * std::hypot(ax - bx, ay - by));
			se += 0.5 * (ax + bx), sn += 0.5 * (ay + by);
		}
		auto median = [](std::vector<double> v) {
			if (v.empty()) return 0.0;
			std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
			return v[v.size() / 2];
		};
		if (!common.empty())
			std::printf("per-landmark offset of the detections (%zu landmarks seen both ways): mean east %+.3f north %+.3f m, "
						"median |common| %.3f m, median |direction-dependent| %.3f m\n",
				common.size(), se / double(common.size()), sn / double(common.size()), median(common), median(half));
	}
	std::printf("class by diameter: %d of %d matched detections classified, %.1f %% correct\n", visible.classified,
		visible.truePositives, visible.classified ? pct(double(visible.classCorrect) / visible.classified) : 0.0);
	if (visible.classified)
	{
		const auto tr = classIndex(LandmarkClass::Trunk), p = classIndex(LandmarkClass::Pole);
		std::printf("class by diameter per surveyed class: trunks %d / %d right, poles %d / %d right\n",
			visible.correctByClass[tr], visible.classifiedByClass[tr], visible.correctByClass[p], visible.classifiedByClass[p]);
	}
}

// The RTK track in the map frame with the odometry: per frame, the window of the nearest
// frames at least minTrackStep away, and the direction of motion.
struct Track
{
	const std::vector<DatasetFrame>& frames;
	std::vector<mrpt::math::TPoint3D> enu;
	double minTrackStep;

	Track(const std::vector<DatasetFrame>& f, const GeoOrigin& origin, double step) : frames(f), minTrackStep(step)
	{
		for (const auto& fr : frames) enu.push_back(origin.toLocal(fr.rtk));
	}
	std::pair<std::size_t, std::size_t> window(std::size_t i) const
	{
		long j = long(i), l = long(i);
		while (j > 0 && std::hypot(enu[i].x - enu[j].x, enu[i].y - enu[j].y) < minTrackStep && long(i) - j < 40) --j;
		while (l + 1 < long(frames.size()) && std::hypot(enu[l].x - enu[i].x, enu[l].y - enu[i].y) < minTrackStep &&
			   l - long(i) < 40)
			++l;
		return std::make_pair(std::size_t(j), std::size_t(l));
	}
	// Odometry tells forward from reverse motion, but its frame may face either way relative
	// to the LiDAR: the direction the robot moves most of the time is taken as forward.
	int odomSign(std::size_t j, std::size_t l) const
	{
		const double odx = frames[l].odomX - frames[j].odomX, ody = frames[l].odomY - frames[j].odomY;
		return odx * std::cos(frames[j].odomYaw()) + ody * std::sin(frames[j].odomYaw()) >= 0 ? 1 : -1;
	}
	int forwardSign() const
	{
		int votes = 0;
		for (std::size_t i = 0; i < frames.size(); ++i)
		{
			const auto [j, l] = window(i);
			if (std::hypot(enu[l].x - enu[j].x, enu[l].y - enu[j].y) >= 1.5 * minTrackStep) votes += odomSign(j, l);
		}
		return votes >= 0 ? 1 : -1;
	}
};

// A CSV file with its header line, or none for an empty path; closed when it goes.
using CsvFile = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

CsvFile openCsv(const std::string& path, const char* header)
{
	if (path.empty()) return {nullptr, &std::fclose};
	CsvFile f(std::fopen(path.c_str(), "w"), &std::fclose);
	if (!f) throw Error(path + ": cannot write");
	std::fprintf(f.get(), "%s\n", header);
	return f;
}

// The LiDAR's pose in the map frame (position, cos and sin of its yaw) at frame i with the
// track heading: the RTK position at the scan's time, frame i + delay (linear between frames).
struct SensorPose
{
	double x, y, c, s;
};

SensorPose sensorPoseAt(const EvalArgs& a, const Track& track, std::size_t i, double heading)
{
	const auto& enu = track.enu;
	const double ft = std::clamp(double(i) + a.rtkDelayFrames, 0.0, double(enu.size() - 1));
	const std::size_t f0 = std::size_t(std::floor(ft)), f1 = std::min(f0 + 1, enu.size() - 1);
	const double w1 = ft - double(f0);
	const double px = (1 - w1) * enu[f0].x + w1 * enu[f1].x, py = (1 - w1) * enu[f0].y + w1 * enu[f1].y;
	const double sensorYaw = heading + a.lidarYawDeg * M_PI / 180;
	return {px + a.lidarForward * std::cos(heading) - a.lidarLeft * std::sin(heading),
		py + a.lidarForward * std::sin(heading) + a.lidarLeft * std::cos(heading), std::cos(sensorYaw),
		std::sin(sensorYaw)};
}

// A point of the scan frame in the map frame: the alignment's correction, then the sensor pose.
mrpt::math::TPoint2D toWorld(const mrpt::poses::CPose2D& correction, const SensorPose& sp, double x, double y)
{
	double qx, qy;
	correction.composePoint(x, y, qx, qy);
	return {sp.x + sp.c * qx - sp.s * qy, sp.y + sp.s * qx + sp.c * qy};
}

// The survey shifted into the RTK frame: the landmarks scored against, and the area in which a
// false positive is judged (farther than surveyMargin outside the survey's hull it is not).
struct EvalReference
{
	std::vector<ReferenceLandmark> landmarks;
	SurveyedArea area;
};

EvalReference shiftedReference(const EvalArgs& a, const MapGeometry& map)
{
	std::vector<ReferenceLandmark> landmarks;
	for (const auto& l : map.landmarks)
		landmarks.push_back({l.x - a.surveyShift[0], l.y - a.surveyShift[1], l.cls, true});
	std::vector<Landmark> shiftedSurvey = map.landmarks;
	for (auto& l : shiftedSurvey) l.x -= a.surveyShift[0], l.y -= a.surveyShift[1];
	return {std::move(landmarks), SurveyedArea(shiftedSurvey, a.surveyMargin)};
}

// The heading of frame i's reference pose, from the track window and the odometry's direction
// of motion, and its signed step length [m/frame]; none when the robot stands or turns.
struct FrameMotion
{
	double heading, signedStep;
};

std::optional<FrameMotion> frameMotion(const EvalArgs& a, const Track& track, std::size_t i, int forwardSign)
{
	const auto& enu = track.enu;
	const auto& frames = track.frames;
	const auto [j, l] = track.window(i);
	const double dx = enu[l].x - enu[j].x, dy = enu[l].y - enu[j].y;
	const double turn = std::remainder(frames[l].odomYaw() - frames[j].odomYaw(), 2 * M_PI);
	if (std::hypot(dx, dy) < 1.5 * a.minTrackStep || std::abs(turn) > a.maxTurnDeg * M_PI / 180) return std::nullopt;
	const bool forward = track.odomSign(j, l) == forwardSign;
	double heading = std::atan2(dy, dx);
	if (!forward) heading += M_PI;	// reversing
	const double stepLen = std::hypot(dx, dy) / double(std::max<std::size_t>(1, l - j));
	return FrameMotion{heading, stepLen * (forward ? 1 : -1)};
}

// The surveyed landmarks within range of the sensor, in the sensor frame, with their index in
// mapLm and their range and bearing; those near the range limits are not counted (optional).
// After the alignment, `visible` un-counts those hidden behind a closer landmark (angular
// overlap of trunk-sized discs) and `observable` those with fewer than 2 returns within 0.12 m
// of the centre (what no detector working on this scan could find).
struct FrameReferences
{
	std::vector<ReferenceLandmark> inRange, visible, observable;
	std::vector<std::size_t> ids;  // index in mapLm
	std::vector<std::pair<double, double>> polar;  // range, bearing

	FrameReferences(const std::vector<ReferenceLandmark>& mapLm, const SensorPose& sp,
		const TLidarLandmarkDetectorOptions& opts)
	{
		const double maxR = opts.maxRange;
		for (const auto& m : mapLm)
		{
			const double ex = m.x - sp.x, ey = m.y - sp.y;
			ReferenceLandmark r{sp.c * ex + sp.s * ey, -sp.s * ex + sp.c * ey, m.cls, true};
			const double rr = std::hypot(r.x, r.y);
			if (rr > maxR + 0.5) continue;
			r.counted = rr >= opts.minRange + 0.1 && rr <= maxR - 0.1;
			inRange.push_back(r);
			ids.push_back(std::size_t(&m - mapLm.data()));
			polar.emplace_back(rr, std::atan2(r.y, r.x));
		}
	}
	void classify(const PlanarScan& scan, double maxRange, double occluderRadius)
	{
		visible = inRange;
		hideOccluded(visible, polar, occluderRadius);
		observable = visible;
		keepObservable(scan, maxRange, observable);
	}
	// 0 out of range / 1 occluded / 2 visible / 3 observable
	int countedLevel(std::size_t v) const
	{
		return inRange[v].counted ? (visible[v].counted ? (observable[v].counted ? 3 : 2) : 1) : 0;
	}
};

// World-frame offset of each matched detection from its surveyed landmark, split by the
// direction of travel (north- or southbound half-plane of the heading).
void addResiduals(const std::vector<DetectionMatch>& matches, const std::vector<BevLandmark>& det,
	const mrpt::poses::CPose2D& correction, const SensorPose& sp, double heading,
	const std::vector<ReferenceLandmark>& mapLm, const std::vector<std::size_t>& refIds, EvalTotals& t)
{
	for (const auto& mt : matches)
	{
		const auto w = toWorld(correction, sp, det[mt.detection].x, det[mt.detection].y);
		const auto& m = mapLm[refIds[mt.reference]];
		auto& acc = t.residuals[refIds[mt.reference]][std::sin(heading) >= 0 ? 0 : 1];
		acc[0] += w.x - m.x;
		acc[1] += w.y - m.y;
		acc[2] += 1;
	}
}

// One frame's detections scored against its references, into the totals and the CSV files:
// recall / precision (in range, unoccluded, observable), the offsets of the observable matches,
// the detections on the map's walls and the false positives outside the surveyed area.
struct FrameContext
{
	const EvalArgs& a;
	const MapGeometry& map;
	const EvalReference& reference;
	std::FILE* csv;
	std::FILE* dcsv;
};

void scoreFrame(const FrameContext& ctx, const DatasetFrame& frame, const mrpt::math::TPoint3D& rtk,
	const FrameMotion& motion, const std::vector<BevLandmark>& det, const FrameReferences& refs,
	const SensorPose& sp, const mrpt::poses::CPose2D& correction, EvalTotals& t)
{
	const EvalArgs& a = ctx.a;
	std::vector<DetectionMatch> obsMatches;
	t.observable += scoreDetections(det, refs.observable, a.gate, &obsMatches);
	addResiduals(obsMatches, det, correction, sp, motion.heading, ctx.reference.landmarks, refs.ids, t);
	const DetectionScore sa = scoreDetections(det, refs.inRange, a.gate);
	std::vector<DetectionMatch> visMatches;
	std::vector<char> falsePositive;
	const DetectionScore sv = scoreDetections(det, refs.visible, a.gate, &visMatches, &falsePositive);
	std::vector<int> detRef(det.size(), -1), refFound(refs.inRange.size(), 0);  // matched reference / matched
	for (const auto& mt : visMatches) detRef[mt.detection] = int(mt.reference), refFound[mt.reference] = 1;
	for (std::size_t u = 0; u < det.size(); ++u)
	{
		const auto w = toWorld(correction, sp, det[u].x, det[u].y);
		// On the semantic walls (the map the filter uses) within the wall gate: a false
		// positive there (a stake, an unsurveyed plant) still agrees with the map.
		t.onWall += distanceToWalls(ctx.map, w.x, w.y) <= a.wallGate;
		++t.detections;
		const bool inside = ctx.reference.area.contains(w.x, w.y);
		t.outsideFalse += falsePositive[u] && !inside;
		// kind det: counted = inside the surveyed area, status 1 true / 0 false positive / 2 absorbed
		if (ctx.dcsv)
			std::fprintf(ctx.dcsv, "%lld,det,%.4f,%.4f,%.4f,%.4f,-,%d,%d,%d,%.4f,%d\n", frame.index, w.x, w.y, det[u].x,
				det[u].y, inside ? 1 : 0, detRef[u] >= 0 ? 1 : (falsePositive[u] ? 0 : 2), det[u].numPoints,
				2 * det[u].radius, detRef[u] >= 0 ? int(refs.ids[std::size_t(detRef[u])]) : -1);
	}
	// kind ref: counted 0 out of range / 1 occluded / 2 visible / 3 observable, status 1 found
	if (ctx.dcsv)
		for (std::size_t v = 0; v < refs.inRange.size(); ++v)
		{
			const auto& r = refs.inRange[v];
			const auto w = toWorld(correction, sp, r.x, r.y);
			std::fprintf(ctx.dcsv, "%lld,ref,%.4f,%.4f,%.4f,%.4f,%s,%d,%d,0,0,%d\n", frame.index, w.x, w.y, r.x, r.y,
				r.cls == LandmarkClass::Pole ? "pole" : "trunk", refs.countedLevel(v), refFound[v], int(refs.ids[v]));
		}
	t.all += sa;
	t.visible += sv;
	++t.used;
	if (ctx.csv)
	{
		int nref = 0, nvis = 0;
		for (std::size_t k = 0; k < refs.inRange.size(); ++k)
			nref += refs.inRange[k].counted, nvis += refs.visible[k].counted;
		std::fprintf(ctx.csv, "%lld,%.3f,%.3f,%.4f,%d,%d,%zu,%d,%d,%d,%.4f,%.4f,%.5f,%.4f\n", frame.index, rtk.x, rtk.y,
			motion.heading, nref, nvis, det.size(), sv.truePositives, sv.falsePositives, sv.falseNegatives,
			correction.x(), correction.y(), correction.phi(), motion.signedStep);
	}
}

// The detector options of a localiser configuration (`frontend.detector`, as spf localize
// reads them); the configuration's other sections are spf localize's and are not read here.
TLidarLandmarkDetectorOptions detectorOptions(const EvalArgs& a)
{
	TLidarLandmarkDetectorOptions opts;
	if (!a.config.empty()) YamlSection::fromFile(a.config).section("frontend").options("detector", opts);
	return opts;
}

void runEvalLidar(const EvalArgs& a)
{
	TLidarLandmarkDetectorOptions opts = detectorOptions(a);
	const MapGeometry map =
		buildMapFromSurvey(a.survey, a.surveyConfig.empty() ? SurveyConfig{} : loadSurveyConfig(a.surveyConfig));
	opts.resolveRowSpacing(map);
	std::printf("row spacing %.3f m%s\n", opts.rowSpacing, opts.rowSpacing > 0 ? "" : " (row filter off)");
	const LidarLandmarkDetector detector(opts);
	const DatasetReader dataset(a.dataset, true);
	const auto& frames = dataset.frames();
	const EvalReference reference = shiftedReference(a, map);
	const Track track(frames, map.origin, a.minTrackStep);

	const CsvFile csv =
		openCsv(a.csv, "index,x,y,heading,reference,visible,detections,tp,fp,fn,align_x,align_y,align_yaw,step");
	const CsvFile dcsv = openCsv(a.detCsv, "index,kind,wx,wy,sx,sy,cls,counted,status,npts,diam,lm");
	const FrameContext ctx{a, map, reference, csv.get(), dcsv.get()};
	EvalTotals t;
	t.residuals.resize(reference.landmarks.size());
	const double maxR = opts.maxRange;
	const int forwardSign = track.forwardSign();
	for (std::size_t i = 0; i < frames.size(); i += std::size_t(a.stride))
	{
		if ((a.firstIndex >= 0 && frames[i].index < a.firstIndex) || (a.lastIndex >= 0 && frames[i].index > a.lastIndex))
			continue;
		const auto motion = frameMotion(a, track, i, forwardSign);
		if (!motion)
		{
			++t.skipped;
			continue;
		}
		const PlanarScan scan = toPlanarScan(readLidarCsv(frames[i].lidarPath));
		LidarDetectionStats st;
		const auto det = detector.detectInSensorFrame(scan, &st);
		addClusterStats(t.clusters, st);
		const SensorPose sp = sensorPoseAt(a, track, i, motion->heading);
		FrameReferences refs(reference.landmarks, sp, opts);
		mrpt::poses::CPose2D correction;  // scan frame -> reference frame
		if (a.align && !alignReferences(scan, maxR, refs.inRange, correction))
		{
			++t.unaligned;
			continue;
		}
		refs.classify(scan, maxR, a.occluderRadius);
		if (frames[i].index == a.plotFrame) plotFrame(a.plotPath, scan, det, refs.visible, maxR + 0.5);
		scoreFrame(ctx, frames[i], track.enu[i], *motion, det, refs, sp, correction, t);
		if (t.used % 200 == 0) std::fprintf(stderr, "  %d frames evaluated\n", t.used);
	}
	printEvalReport(a, opts, t);
}

void setupFrontendCommands(CLI::App& app)
{
	auto* fe = app.add_subcommand("frontend", "Semantic front-end tools");
	fe->require_subcommand(1);
	auto args = std::make_shared<EvalArgs>();
	auto* ev = fe->add_subcommand("eval-lidar",
		"Recall/precision of the LiDAR landmark detector on a dataset folder (data.csv + lidar/*.csv) "
		"against a surveyed map, with the RTK track as the reference pose");
	ev->add_option("--dataset", args->dataset, "Folder with data.csv")->required();
	ev->add_option("--survey", args->survey, "Landmark survey (GeoJSON, ...; see docs/survey.md)")->required();
	ev->add_option("--survey-config", args->surveyConfig,
		"Survey interpretation (YAML, docs/survey.md); default: the built-in (Riseholme) schema");
	ev->add_option("--config", args->config,
		"Localiser configuration (YAML, as spf localize --config): its frontend.detector options; default: the built-in ones");
	ev->add_option("--stride", args->stride, "Use every N-th frame")->check(CLI::PositiveNumber);
	ev->add_option("--gate", args->gate, "Match distance [m]")->check(CLI::PositiveNumber);
	ev->add_option("--lidar-forward", args->lidarForward, "LiDAR ahead of the GPS antenna [m]");
	ev->add_option("--lidar-left", args->lidarLeft, "LiDAR left of the GPS antenna [m]");
	ev->add_option("--lidar-yaw", args->lidarYawDeg, "LiDAR yaw on the robot [deg]");
	ev->add_option("--rtk-delay", args->rtkDelayFrames, "RTK fix delay behind the scan [frames]");
	ev->add_option("--max-turn", args->maxTurnDeg,
		"Frames turning more than this over the track window are skipped (odometry) [deg]; large values with --align");
	ev->add_option("--survey-shift", args->surveyShift, "Offset of the survey from the RTK frame, east north [m]")
		->expected(2);
	ev->add_option("--first-index", args->firstIndex, "First data.csv index evaluated");
	ev->add_option("--last-index", args->lastIndex, "Last data.csv index evaluated");
	ev->add_option("--plot-frame", args->plotFrame, "Draw this frame (data.csv index) to --plot");
	ev->add_option("--plot", args->plotPath, "PNG path for --plot-frame");
	ev->add_flag("--align", args->align,
		"Correct each reference pose by aligning the frame's LiDAR returns to the survey (ICP)");
	ev->add_option("--csv", args->csv, "Per-frame results CSV");
	ev->add_option("--detections-csv", args->detCsv, "Per-detection and per-reference CSV (world and sensor frame)");
	ev->add_option("--survey-margin", args->surveyMargin,
		"False positives farther than this outside the survey's convex hull are not judged [m]");
	ev->callback([args] { runEvalLidar(*args); });
}
SPF_REGISTER_COMMANDS(setupFrontendCommands)
}  // namespace
