#pragma once
// The LiDAR landmark detector scored frame by frame against a surveyed map, given a reference
// pose of the sensor per frame (e.g. the RTK track): what `spf frontend eval-lidar` reports and
// what `spf sim stats` compares between a real and a simulated recording.

#include <mrpt/poses/CPose2D.h>

#include <vector>

#include "libspf/frontend/DetectionEvaluation.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/frontend/PlanarScan.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf::frontend
{
struct LidarEvaluationOptions
{
	double gate = 0.3;	//!< match distance [m]
	/** A landmark is hidden behind a closer one whose disc of this radius covers its bearing [m]. */
	double occluderRadius = 0.06;
	double wallGate = 0.3;	//!< detections this close to a semantic wall are "on the map" [m]
	/** Correct each reference pose by aligning the scan's returns to the surveyed landmark
	 * surfaces (robust point-to-circle ICP); frames that do not align are left out. */
	bool align = false;
};

/** One frame's evaluation. References are in the (corrected) sensor frame; `counted` marks the
 * references each score requires. */
struct LidarFrameEvaluation
{
	std::vector<BevLandmark> detections;  //!< sensor frame
	std::vector<ReferenceLandmark> inRange;	 //!< counted: inside the detector's range (margins 0.1 m)
	std::vector<ReferenceLandmark> visible;	 //!< counted: ... and not hidden behind a closer landmark
	/** counted: ... and at least 2 returns within 0.12 m of its centre (any detector could find it). */
	std::vector<ReferenceLandmark> observable;
	DetectionScore all, unoccluded, observed;
	LidarDetectionStats clusters;
	int onWall = 0;	 //!< detections within wallGate of a semantic wall
	int validBeams = 0, beams = 0;
	mrpt::poses::CPose2D correction;  //!< scan frame -> reference frame (identity without align)
};

/** Totals over the evaluated frames. */
struct LidarEvaluationTotals
{
	DetectionScore all, unoccluded, observed;
	LidarDetectionStats clusters;
	long onWall = 0, detections = 0, validBeams = 0, beams = 0;
	int frames = 0, unaligned = 0;
	void add(const LidarFrameEvaluation& f);
	/** A frame that could not be aligned: only its cluster counters. */
	void addUnaligned(const LidarFrameEvaluation& f);
	/** Fraction of in-range landmarks with >= 2 returns within 0.12 m. */
	double observableFraction() const;
};

/** Per-frame correction of the reference pose: the scan's returns (not the detections, so the
 * score stays independent of the detector) are aligned to the surveyed trunk/post surfaces by
 * a few robust point-to-circle ICP iterations with a shrinking gate. Returns false when too few
 * returns support it or the correction is implausibly large. On success `ref` is moved into the
 * corrected sensor frame and `correction` maps the scan frame to the reference frame. */
bool alignReferences(const PlanarScan& scan, double maxRange, std::vector<ReferenceLandmark>& ref,
	mrpt::poses::CPose2D& correction);

/** Un-counts the references hidden behind a closer one: `polar[k]` = (range, bearing) of ref[k]
 * as seen from the sensor, hidden = within the angle a disc of `occluderRadius` subtends. */
void hideOccluded(std::vector<ReferenceLandmark>& ref, const std::vector<std::pair<double, double>>& polar,
	double occluderRadius);

/** Un-counts the references with fewer than 2 valid returns (range <= maxRange) within 0.12 m
 * of their centre: what no detector working on this scan could find. */
void keepObservable(const PlanarScan& scan, double maxRange, std::vector<ReferenceLandmark>& ref);

/** The area a survey covers: the convex hull of its landmarks grown by a margin. Outside it the
 * survey says nothing (a hedge beyond the last row, trees at the field's edge): a detection
 * there can be neither confirmed nor refuted. */
class SurveyedArea
{
   public:
	SurveyedArea(const std::vector<Landmark>& landmarks, double margin);
	bool contains(double x, double y) const;

   private:
	std::vector<std::pair<double, double>> m_hull;	// counter-clockwise
	double m_margin;
};

class LidarDetectionEvaluator
{
   public:
	LidarDetectionEvaluator(const MapGeometry& map, const LidarLandmarkDetector& detector, LidarEvaluationOptions opts = {});

	/** Scores `scan`, taken with the sensor at (x, y, yaw) in the map frame. False when
	 * alignment was asked for and failed (the frame is not evaluated). */
	bool evaluate(const PlanarScan& scan, double x, double y, double yaw, LidarFrameEvaluation& out) const;

   private:
	const MapGeometry& m_map;
	const LidarLandmarkDetector& m_detector;
	LidarEvaluationOptions m_opts;
};
}  // namespace spf::frontend
