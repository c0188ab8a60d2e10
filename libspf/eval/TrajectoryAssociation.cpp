#include "libspf/eval/TrajectoryAssociation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "libspf/core/Error.h"

namespace spf::eval
{
void matchTimeIndices(
	const std::vector<double>& shortStamps, const std::vector<double>& longStampsIn, double maxDiff,
	double longOffset, std::vector<std::size_t>& shortIndex, std::vector<std::size_t>& longIndex)
{
	shortIndex.clear();
	longIndex.clear();
	if (longStampsIn.empty()) return;
	std::vector<double> longStamps(longStampsIn);
	for (auto& s : longStamps) s += longOffset;

	if (!std::is_sorted(longStamps.begin(), longStamps.end()))
	{
		for (std::size_t i = 0; i < shortStamps.size(); ++i)
		{
			std::size_t best = 0;
			double bestDiff = std::numeric_limits<double>::infinity();
			for (std::size_t j = 0; j < longStamps.size(); ++j)
			{
				const double d = std::abs(longStamps[j] - shortStamps[i]);
				if (d < bestDiff)
				{
					bestDiff = d;
					best = j;
				}
			}
			if (bestDiff <= maxDiff)
			{
				shortIndex.push_back(i);
				longIndex.push_back(best);
			}
		}
		return;
	}

	const double first = longStamps.front(), last = longStamps.back();
	for (std::size_t i = 0; i < shortStamps.size(); ++i)
	{
		const double s = shortStamps[i];
		if (s < first - maxDiff || s > last + maxDiff) continue;
		// First long stamp strictly greater than s, clamped to the last one.
		std::size_t upper = static_cast<std::size_t>(
			std::upper_bound(longStamps.begin(), longStamps.end(), s) - longStamps.begin());
		if (upper >= longStamps.size()) upper = longStamps.size() - 1;
		const double diffUpper = longStamps[upper] - s;
		const double diffLower =
			upper > 0 ? s - longStamps[upper - 1] : std::numeric_limits<double>::infinity();
		std::size_t best;
		if (diffUpper <= maxDiff && diffUpper < diffLower)
			best = upper;
		else if (diffLower <= maxDiff && diffLower <= diffUpper)
			best = upper - 1;  // a tie goes to the earlier neighbour
		else
			continue;
		shortIndex.push_back(i);
		longIndex.push_back(best);
	}
}

Association associate(const std::vector<TumPose>& ref, const std::vector<TumPose>& est, const AssociationOptions& opts)
{
	if (ref.empty()) throw Error("association: the reference trajectory is empty");
	if (est.empty()) throw Error("association: the estimated trajectory is empty");
	if (!(opts.tMaxDiff >= 0)) throw Error("association: t_max_diff must be >= 0");
	std::vector<double> refStamps, estStamps;
	for (const auto& p : ref) refStamps.push_back(p.t);
	for (const auto& p : est) estStamps.push_back(p.t);

	Association a;
	a.estimateIsShort = !(est.size() > ref.size());
	if (a.estimateIsShort)
		// The offset belongs to the estimate: moving the (long) reference by -offset is the same.
		matchTimeIndices(estStamps, refStamps, opts.tMaxDiff, -opts.tOffset, a.estIndex, a.refIndex);
	else
		matchTimeIndices(refStamps, estStamps, opts.tMaxDiff, opts.tOffset, a.refIndex, a.estIndex);
	if (a.size() == 0)
		throw Error(
			"association: no matching timestamps between reference and estimate with t_max_diff " +
			std::to_string(opts.tMaxDiff) + " s and t_offset " + std::to_string(opts.tOffset) + " s");
	return a;
}
}  // namespace spf::eval
