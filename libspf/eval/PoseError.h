#pragma once
// Absolute and relative pose errors (APE, RPE) on associated pose lists, with evo 1.38.1's
// definitions, plus a world-frame RPE that does not depend on the trajectories' headings.

#include <Eigen/Geometry>
#include <cstddef>
#include <utility>
#include <vector>

#include "libspf/io/TumTrajectory.h"

namespace spf::eval
{
using Pose3 = Eigen::Isometry3d;

/** The rigid pose of a TUM line (the quaternion is normalised). */
Pose3 toPose(const TumPose& p);
/** The poses at the given indices (all when `index` is empty). */
std::vector<Pose3> toPoses(const std::vector<TumPose>& poses, const std::vector<std::size_t>& index = {});

/** Projects a pose onto the xy plane: z = 0, orientation = its yaw about +z only. */
Pose3 projectToPlane(const Pose3& p);

/** APE, translation part: || p_est,i - p_ref,i ||. */
std::vector<double> apeTranslation(const std::vector<Pose3>& ref, const std::vector<Pose3>& est);
/** APE, rotation angle [deg] of R_ref,i^-1 R_est,i. */
std::vector<double> apeRotationDeg(const std::vector<Pose3>& ref, const std::vector<Pose3>& est);

enum class DeltaUnit
{
	Frames,	 //!< pairs (0, d), (d, 2d), ...
	Meters	 //!< a new index each time the estimate's accumulated path length reaches >= d
};
using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

/** Consecutive RPE index pairs chosen on the estimate. Throws spf::Error if delta is not positive
 * (or not an integer in frames) or no pair results. */
IndexPairs rpePairs(const std::vector<Pose3>& est, double delta, DeltaUnit unit);

/** The RPE pose error E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) (Q reference, P estimate). */
Pose3 rpeErrorPose(const Pose3& Qi, const Pose3& Qj, const Pose3& Pi, const Pose3& Pj);
/** || t(E_ij) || for each pair. */
std::vector<double> rpeTranslation(
	const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const IndexPairs& pairs);
/** Rotation angle of E_ij [deg] for each pair. */
std::vector<double> rpeRotationDeg(
	const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const IndexPairs& pairs);
/** World-frame RPE: || (p_est,j - p_est,i) - (p_ref,j - p_ref,i) ||, the displacement error
 * without rotating it into each trajectory's own heading (insensitive to wrong or missing
 * orientations in the reference). */
std::vector<double> rpeTranslationWorld(
	const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const IndexPairs& pairs);
}  // namespace spf::eval
