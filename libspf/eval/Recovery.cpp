#include "libspf/eval/Recovery.h"

#include <algorithm>
#include <limits>

#include "libspf/core/Error.h"

namespace spf::eval
{
RecoveryResult measureRecovery(const std::vector<double>& stamps, const std::vector<Eigen::Vector2d>& gt,
	const std::vector<Eigen::Vector2d>& est, const std::vector<bool>& corridorOk, const RecoveryOptions& opts)
{
	const std::size_t n = stamps.size();
	if (gt.size() != n || est.size() != n || (!corridorOk.empty() && corridorOk.size() != n))
		throw Error("recovery: stamps, ground truth, estimate and corridor flags differ in size");
	if (n == 0) throw Error("recovery: no poses");
	if (!(opts.tolerance > 0) || !(opts.holdS >= 0) || !(opts.maxSpeed > 0))
		throw Error("recovery: need tolerance > 0, hold >= 0 and max speed > 0");
	RecoveryResult r;
	r.startIndex = static_cast<std::size_t>(std::lower_bound(stamps.begin(), stamps.end(), opts.fromS) - stamps.begin());
	if (r.startIndex == n) throw Error("recovery: no pose at or after the start instant");

	auto ok = [&](std::size_t i) {
		return (est[i] - gt[i]).norm() <= opts.tolerance && (corridorOk.empty() || corridorOk[i]);
	};
	std::vector<double> path(n, 0.0);  // GT path length from startIndex
	for (std::size_t i = r.startIndex + 1; i < n; ++i)
	{
		const double step = (gt[i] - gt[i - 1]).norm();
		path[i] = path[i - 1] + (step > opts.maxSpeed * (stamps[i] - stamps[i - 1]) ? 0.0 : step);
	}
	r.pathAfterStart = path[n - 1];

	// The first pose from which every pose for holdS seconds (or to the end) is within tolerance.
	constexpr std::size_t kNoRun = std::numeric_limits<std::size_t>::max();
	std::size_t runStart = kNoRun;
	for (std::size_t i = r.startIndex; i < n; ++i)
	{
		if (!ok(i))
		{
			runStart = kNoRun;
			continue;
		}
		if (runStart == kNoRun) runStart = i;
		if (stamps[i] - stamps[runStart] >= opts.holdS || i + 1 == n)
		{
			r.recoveredIndex = runStart;
			r.distance = path[runStart];
			r.time = stamps[runStart] - stamps[r.startIndex];
			break;
		}
	}
	return r;
}
}  // namespace spf::eval
