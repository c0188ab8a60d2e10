#pragma once
// The whole evo-style pipeline on two TUM trajectories: associate, then (optionally) align,
// then compute APE and RPE. Optionally planar: both trajectories projected onto the xy plane
// and aligned with SE(2) (Sim(2) with scale) instead of SE(3).

#include <optional>
#include <vector>

#include "libspf/eval/ErrorStatistics.h"
#include "libspf/eval/PoseError.h"
#include "libspf/eval/TrajectoryAssociation.h"
#include "libspf/geometry/Umeyama.h"

namespace spf::eval
{
struct EvaluationOptions
{
	AssociationOptions association;
	bool align = false;	 //!< Umeyama rotation + translation (evo `-a`)
	bool correctScale = false;	//!< with `align`: Sim(3); alone: scale only (evo `-s`)
	bool planar = false;  //!< project onto xy first; alignment is then SE(2)/Sim(2) in xy
	double rpeDelta = 1;
	DeltaUnit rpeUnit = DeltaUnit::Frames;
};

struct EvaluationResult
{
	std::size_t refPoses = 0, estPoses = 0;
	Association association;
	std::vector<double> stamps;	 //!< the reference's stamps of the associated pairs
	std::vector<Pose3> ref, est;  //!< associated (and, for est, aligned / projected) poses
	std::optional<Sim3> alignment;	//!< applied to the estimate (planar: a rotation about z)

	std::vector<double> apeErrors;	//!< translation APE per associated pair [m]
	ErrorStatistics apeTranslation, apeRotationDeg;
	IndexPairs rpePairs;
	ErrorStatistics rpeTranslation, rpeRotationDeg, rpeTranslationWorld;
};

/** Throws spf::Error for empty trajectories, no association, a degenerate alignment or a
 * delta that gives no RPE pair. */
EvaluationResult evaluateTrajectories(
	const std::vector<TumPose>& ref, const std::vector<TumPose>& est, const EvaluationOptions& opts);

/** Applies a similarity to a pose as evo does: position scaled, then rotated and translated;
 * orientation rotated. */
Pose3 applySimilarity(const Sim3& T, const Pose3& p);

/** The (x, y) positions of poses, e.g. of EvaluationResult::ref / est for the vineyard
 * metrics and the recovery measure. */
std::vector<Eigen::Vector2d> planarPositions(const std::vector<Pose3>& poses);
}  // namespace spf::eval
