#pragma once
// Recovery after a perturbation (a wrong-row start, a kidnap): the ground-truth path length
// driven from a given instant until the estimate is back, i.e. within a distance of the ground
// truth (and, when corridors are known, in the right corridor) and stays so for a while.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace spf::eval
{
struct RecoveryOptions
{
	double fromS = 0;  //!< start instant [s] (the stamps' time base)
	double tolerance = 0.5;	 //!< [m] translation error that counts as recovered
	double holdS = 3.0;	 //!< [s] the error must stay within tolerance this long (or to the end)
	/** [m/s] a ground-truth step faster than this is a teleport (a kidnap), not travel: it adds
	 * nothing to the path length. */
	double maxSpeed = 5.0;
};

struct RecoveryResult
{
	std::size_t startIndex = 0;	 //!< first pose at or after fromS
	std::optional<std::size_t> recoveredIndex;	//!< first pose of the recovered stretch
	std::optional<double> distance;	 //!< GT path length from startIndex to recoveredIndex [m]
	std::optional<double> time;	 //!< [s] likewise
	double pathAfterStart = 0;	//!< GT path length from startIndex to the end [m]
};

/** stamps, gt, est: associated poses in time order; `corridorOk` (optional, same size): per pose,
 * false where the estimate is in another corridor than the ground truth. Throws spf::Error for
 * mismatched sizes, no poses, or no pose at or after fromS. */
RecoveryResult measureRecovery(const std::vector<double>& stamps, const std::vector<Eigen::Vector2d>& gt,
	const std::vector<Eigen::Vector2d>& est, const std::vector<bool>& corridorOk, const RecoveryOptions& opts);
}  // namespace spf::eval
