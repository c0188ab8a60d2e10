#pragma once
// Vineyard-specific accuracy of an estimated trajectory against ground truth, given the map:
// - the published metrics (nearest row line, "row correct", cross-track to that line), kept
//   for comparison although a perfect estimate in mid-corridor scores ~half a row spacing;
// - corridor metrics: which corridor (between two adjacent rows, or beyond the outer rows) the
//   robot is in, the lateral error across the corridor's centre line, and wrong-corridor
//   episodes with the path length driven in them;
// with headland poses (beyond the row ends) reported separately.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "libspf/eval/ErrorStatistics.h"
#include "libspf/geometry/VineyardLayout.h"

namespace spf::eval
{
struct VineyardMetricsOptions
{
	/** A ground-truth pose more than this beyond the ends of its corridor's rows (along the row
	 * axis) is a headland pose [m]. */
	double headlandMargin = 0.0;
};

struct VineyardMetrics
{
	std::size_t poses = 0, inRowPoses = 0, headlandPoses = 0;

	// Published definitions, over all poses.
	double rowCorrectFraction = 0;	//!< nearest row line of the estimate == that of the GT
	ErrorStatistics crossTrackToRowLine;  //!< |distance of the estimate to the GT's nearest row line|

	// Corridor definitions, over the in-row poses (GT not in a headland).
	double corridorCorrectFraction = 0;
	ErrorStatistics crossTrackError;  //!< |offset(est) - offset(GT)| from the GT corridor's centre line
	ErrorStatistics estimateToCentreLine;  //!< |offset(est)| from the GT corridor's centre line
	std::size_t wrongCorridorPoses = 0;
	std::size_t wrongCorridorEpisodes = 0;	//!< maximal runs of consecutive wrong in-row poses
	double wrongCorridorLength = 0;	 //!< GT path length of those runs [m]

	// Translation APE (planar) split by where the GT pose is.
	std::optional<ErrorStatistics> apeInRows, apeHeadland;

	// Per pose (for plots and CSV exports).
	std::vector<std::size_t> gtCorridor, estCorridor;
	std::vector<bool> headland;
};

/** gt[i] and est[i] are associated positions (xy, map frame) in time order. Throws spf::Error if
 * the sizes differ or there are no poses. Statistics over an empty subset have count 0. */
VineyardMetrics computeVineyardMetrics(
	const VineyardLayout& layout, const std::vector<Eigen::Vector2d>& gt, const std::vector<Eigen::Vector2d>& est,
	const VineyardMetricsOptions& opts = {});
}  // namespace spf::eval
