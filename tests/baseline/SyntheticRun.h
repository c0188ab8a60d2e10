#pragma once
// A tiny synthetic recording for the baseline tests: a walled yard with pillars, a robot
// driving a loop, exact odometry and scans, and GPS fixes with a stated sigma, written as an
// observation-only rawlog like the importer's (labels LIDAR / ODOMETRY / GPS).

#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/TumTrajectory.h"

namespace spf::test
{
struct SyntheticRun
{
	std::string rawlog, gtTum;
	std::vector<TumPose> gt;
	std::vector<TumPose> gpsLocal;	//!< the GPS fixes in the local frame (what the rawlog holds)
	GeoOrigin origin{53.268, -0.524, 10.0};
	double gpsSigma = 0.8;
};

/** Writes DIR-prefixed files. `gpsOffset` is added to every fix (a known GPS error). */
SyntheticRun writeSyntheticRun(const std::string& prefix, double gpsOffsetX = 0.5, double gpsOffsetY = -0.3);
}  // namespace spf::test
