#include "libspf/baseline/GpsBaseline.h"

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/geo/TrackHeading.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
GpsBaselineResult gpsBaseline(
	const std::vector<RawlogFrame>& frames, const GeoOrigin& origin, double uere, const TrackHeadingOptions& headingOpts)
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
	// Heading from the direction of motion, smoothed, as for the ground truth.
	const TrackHeading heading = computeTrackHeading(t, x, y, headingOpts);
	for (std::size_t i = 0; i < t.size(); ++i) r.trajectory.push_back(TumPose::planar(t[i], x[i], y[i], heading.yaw[i]));
	return r;
}
}  // namespace spf
