#pragma once
// Trunk and post detection in a single 2D LiDAR scan, for recordings without a camera.
//
// A low-mounted scanner sees a vine trunk (3-10 cm) or a post (7.5-12.5 cm) as a short run
// of consecutive returns, well separated in range from what surrounds it. The detector:
//  1. splits the scan into clusters where consecutive returns jump further than a
//     range-adaptive breakpoint distance (Borges & Aldon's adaptive breakpoint),
//  2. keeps small compact clusters: metric extent, point count consistent with an object
//     of at most maxDiameter at that range, and isolation (no return within a margin in
//     range on either side, which also rejects clusters cut by a closer occluder),
//  3. places the centre by a fixed-radius circle fit behind the returns and measures the
//     diameter from the angle the returns span,
//  4. keeps the detections on the rows: a family of parallel lines a row spacing apart,
//     fitted to all returns of the scan (RowFamily),
//  5. optionally labels it pole/trunk by that diameter, otherwise leaves the class unknown
//     (MapLandmarkClassifier can resolve it).

#include <mrpt/config/CLoadableOptions.h>

#include <vector>

#include "libspf/frontend/FrontendTypes.h"
#include "libspf/frontend/PlanarScan.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf::frontend
{
struct TLidarLandmarkDetectorOptions : public mrpt::config::CLoadableOptions
{
	// --- returns considered ---
	double minRange = 0.3;	//!< [m] closer returns ignored (robot body, noise)
	double maxRange = 4.0;	//!< [m] farther returns ignored (too few points per object)

	// --- segmentation ---
	double breakpointLambdaDeg = 10;  //!< adaptive breakpoint: worst incidence angle [deg]
	double breakpointSigma = 0.015;	 //!< range noise [m]; 3 sigma is added to the breakpoint
	int maxGapBeams = 3;  //!< missing returns (no echo) tolerated inside one cluster

	// --- which clusters are landmarks ---
	int minPoints = 2;	//!< fewer returns: ignored
	double maxDiameter = 0.18;	//!< [m] largest object kept (cluster extent and point count)
	double pointCountSlack = 2;	 //!< extra beams allowed over the count expected for maxDiameter
	double isolationMargin = 0.15;	//!< [m] neighbours must be this much farther (or no return)
	double isolationWidth = 0.05;  //!< [m] lateral width checked on each side of a cluster
	int isolationMinBeams = 1;	//!< ... but at least this many beams per side

	/** [m] detections closer than this are one landmark (a trunk and its stake, a cluster
	 * split by a missing return): merged, weighted by point count. 0 = no merging. */
	double mergeDistance = 0.35;

	// --- rows (the whole scan) ---
	/** [m] distance between neighbouring rows: detections off the row family fitted to the
	 * scan are dropped. kRowSpacingFromMap (the default): the map's row spacing where the
	 * caller has a map (resolveRowSpacing), else off; 0 = off. */
	double rowSpacing = kRowSpacingFromMap;
	double rowTolerance = 0.2;	//!< [m] largest distance of a detection across from a row line
	static constexpr double kRowSpacingFromMap = -1;

	// --- centre and class ---
	double defaultRadius = 0.04;  //!< [m] radius of the circle fitted behind the returns
	/** Label detections pole/trunk by the diameter their angular extent gives (off: on the
	 * Riseholme scans posts and trunks look equally wide, see docs/frontend.md). */
	bool classifyByDiameter = false;
	double poleMinDiameter = 0.09;	//!< [m] diameters >= this are poles

	/** With the default kRowSpacingFromMap, takes the row spacing of `map` (mapRowSpacing). */
	void resolveRowSpacing(const MapGeometry& map);

	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
		const std::string& section) override;
	void dumpToTextStream(std::ostream& out) const override;
	/** Throws spf::Error on inconsistent values. */
	void validate() const;
};

/** Diagnostic counters of one detect() call. */
struct LidarDetectionStats
{
	int clusters = 0, tooFew = 0, tooLarge = 0, notIsolated = 0, badFit = 0, merged = 0, offRow = 0, kept = 0;
};

class LidarLandmarkDetector
{
   public:
	explicit LidarLandmarkDetector(TLidarLandmarkDetectorOptions opts = {});
	const TLidarLandmarkDetectorOptions& options() const { return m_opts; }

	/** Landmarks in the ROBOT frame (through scan.sensorPose). */
	std::vector<BevLandmark> detect(const PlanarScan& scan, LidarDetectionStats* stats = nullptr) const;

	/** Landmarks in the SENSOR frame (the scan's own x/y). */
	std::vector<BevLandmark> detectInSensorFrame(
		const PlanarScan& scan, LidarDetectionStats* stats = nullptr) const;

   private:
	TLidarLandmarkDetectorOptions m_opts;
};

}  // namespace spf::frontend
