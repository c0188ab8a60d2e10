#pragma once
// Timestamp association of a reference and an estimated trajectory, with exactly the rules of
// evo 1.38.1's nearest-time synchronisation (see docs/evaluation.md), so that our metrics are
// computed on the same pose pairs as the published numbers.

#include <cstddef>
#include <vector>

#include "libspf/io/TumTrajectory.h"

namespace spf::eval
{
struct AssociationOptions
{
	double tMaxDiff = 0.01;  //!< max |dt| [s] for two stamps to be associated
	double tOffset = 0.0;  //!< added to the estimate's stamps before matching [s]
};

/** Index pairs into the reference and the estimate, in the order of the shorter trajectory. */
struct Association
{
	std::vector<std::size_t> refIndex, estIndex;
	bool estimateIsShort = true;  //!< which trajectory drove the matching

	std::size_t size() const { return refIndex.size(); }
};

/** For every stamp of `shortStamps`, the nearest of `longStamps + longOffset`, kept when
 * |dt| <= maxDiff (a long stamp may be used more than once). Sorted long stamps: stamps outside
 * [first - maxDiff, last + maxDiff] are skipped and an exact tie goes to the earlier neighbour;
 * unsorted long stamps: linear search, the first minimum wins. Returns (short, long) indices. */
void matchTimeIndices(
	const std::vector<double>& shortStamps, const std::vector<double>& longStamps, double maxDiff,
	double longOffset, std::vector<std::size_t>& shortIndex, std::vector<std::size_t>& longIndex);

/** Associates the reference with the estimate. The trajectory with fewer poses is the short one
 * (on a tie, the estimate); `tOffset` shifts the estimate. Throws spf::Error if no pair is found. */
Association associate(
	const std::vector<TumPose>& ref, const std::vector<TumPose>& est, const AssociationOptions& opts = {});
}  // namespace spf::eval
