#include "libspf/baseline/GpsBaseline.h"

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
GpsBaselineResult gpsBaseline(
	const std::vector<RawlogFrame>& frames, const GeoOrigin& origin, double uere, double minChord)
{
	GpsBaselineResult r;
	r.frames = frames.size();
	std::vector<double> t, x, y;
	for (const auto& f : frames)
	{
		if (!f.gps) continue;
		++r.gpsObservations;
		const auto fix = readGpsFix(*f.gps, uere);
		if (!fix)
		{
			++r.withoutFix;
			continue;
		}
		const auto p = origin.toLocal(fix->position);
		t.push_back(f.stamp());
		x.push_back(p.x);
		y.push_back(p.y);
		r.sigma.push_back(fix->sigma_m);
	}
	if (t.empty()) throw Error("GPS baseline: the rawlog has no GPS fix");
	double yaw = 0;
	const std::size_t n = t.size();
	for (std::size_t i = 0; i < n; ++i)
	{
		const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < n ? i + 1 : i;
		const double dx = x[b] - x[a], dy = y[b] - y[a];
		if (std::hypot(dx, dy) >= minChord) yaw = std::atan2(dy, dx);
		r.trajectory.push_back(TumPose::planar(t[i], x[i], y[i], yaw));
	}
	return r;
}
}  // namespace spf
