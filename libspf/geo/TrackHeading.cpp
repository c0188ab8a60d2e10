#include "libspf/geo/TrackHeading.h"

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
/** Standing still at i: both adjacent steps slower than stopSpeed. */
bool standing(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& y, std::size_t i,
	double stopSpeed)
{
	auto speedTo = [&](std::size_t j) {
		const double dt = std::abs(t[j] - t[i]);
		const double d = std::hypot(x[j] - x[i], y[j] - y[i]);
		return dt > 0 ? d / dt : (d > 0 ? std::numeric_limits<double>::infinity() : 0.0);
	};
	const bool movingBefore = i > 0 && speedTo(i - 1) >= stopSpeed;
	const bool movingAfter = i + 1 < t.size() && speedTo(i + 1) >= stopSpeed;
	return !movingBefore && !movingAfter;
}

/** The chord for the heading at i: the nearest earlier and later positions at least window/2
 * away, within maxGap seconds; both: central chord, one: one-sided chord (starts, stops, ends
 * of the track) with i as its other end; none (creeping): nullopt. */
std::optional<std::pair<std::size_t, std::size_t>> headingChord(const std::vector<double>& t,
	const std::vector<double>& x, const std::vector<double>& y, std::size_t i, const TrackHeadingOptions& opts)
{
	const double half2 = 0.25 * opts.window * opts.window;
	auto far = [&](std::size_t j) {
		const double dx = x[j] - x[i], dy = y[j] - y[i];
		return dx * dx + dy * dy >= half2;
	};
	long back = -1, fwd = -1;
	for (long j = long(i) - 1; j >= 0 && t[i] - t[std::size_t(j)] <= opts.maxGap; --j)
		if (far(std::size_t(j)))
		{
			back = j;
			break;
		}
	for (std::size_t j = i + 1; j < t.size() && t[j] - t[i] <= opts.maxGap; ++j)
		if (far(j))
		{
			fwd = long(j);
			break;
		}
	if (back < 0 && fwd < 0) return std::nullopt;
	return std::make_pair(back >= 0 ? std::size_t(back) : i, fwd >= 0 ? std::size_t(fwd) : i);
}

/** Unreliable frames hold the last reliable heading; those before the first take it. */
void holdUnreliable(TrackHeading& out)
{
	const std::size_t n = out.yaw.size();
	long firstReliable = -1;
	for (std::size_t i = 0; i < n && firstReliable < 0; ++i)
		if (out.reliable[i]) firstReliable = long(i);
	if (firstReliable < 0) return;
	for (std::size_t i = 0; i < std::size_t(firstReliable); ++i) out.yaw[i] = out.yaw[std::size_t(firstReliable)];
	for (std::size_t i = std::size_t(firstReliable) + 1; i < n; ++i)
		if (!out.reliable[i]) out.yaw[i] = out.yaw[i - 1];
}
}  // namespace

TrackHeading computeTrackHeading(
	const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& y,
	const TrackHeadingOptions& opts)
{
	const std::size_t n = t.size();
	if (x.size() != n || y.size() != n) throw Error("track heading: t, x, y sizes differ");
	if (!(opts.window > 0) || !(opts.maxGap > 0) || !(opts.stopSpeed >= 0))
		throw Error("track heading: window and maxGap must be > 0, stopSpeed >= 0");
	TrackHeading out;
	out.yaw.assign(n, 0.0);
	out.reliable.assign(n, false);
	for (std::size_t i = 0; i < n; ++i)
	{
		if (standing(t, x, y, i, opts.stopSpeed)) continue;	 // held, below
		const auto chord = headingChord(t, x, y, i, opts);
		if (!chord) continue;  // creeping: held
		const auto [a, b] = *chord;
		out.yaw[i] = std::atan2(y[b] - y[a], x[b] - x[a]);
		out.reliable[i] = true;
		++out.reliableCount;
	}
	holdUnreliable(out);
	return out;
}
}  // namespace spf
