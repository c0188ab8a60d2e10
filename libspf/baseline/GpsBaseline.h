#pragma once
// The "noisy GPS only" baseline: the degraded fixes of a rawlog as a trajectory in the map's
// local frame, heading from the direction of motion.

#include <vector>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/geo/TrackHeading.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"

namespace spf
{
struct GpsBaselineResult
{
	std::vector<TumPose> trajectory;  //!< one pose per GPS fix, z = 0 (horizontal fixes)
	std::vector<double> sigma;	//!< stated 1-sigma of each fix [m]
	std::size_t frames = 0, gpsObservations = 0, withoutFix = 0;
};

/** Converts every GPS fix (readGpsFix, HDOP x uere when no sigma is stated) with the map's
 * origin. Heading: the direction of motion (computeTrackHeading, as for the ground truth).
 * Throws spf::Error if the rawlog has no fix. */
GpsBaselineResult gpsBaseline(
	const std::vector<RawlogFrame>& frames, const GeoOrigin& origin, double uere = 1.0,
	const TrackHeadingOptions& headingOpts = {});
}  // namespace spf
