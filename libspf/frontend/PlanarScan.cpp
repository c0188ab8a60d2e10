#include "libspf/frontend/PlanarScan.h"

#include <cmath>
#include <string>

#include "libspf/core/Error.h"
#include "libspf/frontend/FrontendTypes.h"

namespace spf::frontend
{
std::size_t SemanticScanData::numSemantic() const
{
	std::size_t n = 0;
	for (const auto& b : beams) n += b.cls != LandmarkClass::Background;
	return n;
}

void SemanticScanData::fillObservation(CObservationSemanticScan& obs) const
{
	obs.beams = beams;
	obs.sensorPose = sensorPose;
	obs.maxRange = maxRange;
}

double PlanarScan::angularStep() const
{
	if (angles.size() < 2) return 0;
	return (double(angles.back()) - angles.front()) / double(angles.size() - 1);
}

void PlanarScan::validate(const char* what) const
{
	if (angles.size() != ranges.size() || valid.size() != ranges.size())
		throw Error(std::string(what) + ": scan arrays differ in size (angles " +
					std::to_string(angles.size()) + ", ranges " + std::to_string(ranges.size()) +
					", valid " + std::to_string(valid.size()) + ")");
	for (std::size_t i = 0; i < ranges.size(); ++i)
	{
		if (!std::isfinite(angles[i]))
			throw Error(std::string(what) + ": beam " + std::to_string(i) + " has a non-finite angle");
		if (i > 0 && !(angles[i] > angles[i - 1]))
			throw Error(std::string(what) + ": beam angles must increase (beam " + std::to_string(i) + ")");
		if (valid[i] && !std::isfinite(ranges[i]))
			throw Error(std::string(what) + ": beam " + std::to_string(i) + " is valid but its range is not finite");
	}
}

PlanarScan toPlanarScan(const LidarScanCsv& csv)
{
	PlanarScan s;
	const std::size_t n = csv.ranges.size();
	s.maxRange = float(csv.rangeMax);
	for (std::size_t i = 0; i < n; ++i)
	{
		const float r = csv.ranges[i];
		s.angles.push_back(float(csv.angle(i)));
		s.ranges.push_back(r);
		s.valid.push_back(std::isfinite(r) && r >= csv.rangeMin && r <= csv.rangeMax);
	}
	s.wrapsAround = n > 1 && csv.angleIncrement * double(n) >= 2 * M_PI - 0.5 * csv.angleIncrement;
	return s;
}

PlanarScan toPlanarScan(const mrpt::obs::CObservation2DRangeScan& obs)
{
	PlanarScan s;
	const std::size_t n = obs.getScanSize();
	s.angles.resize(n);
	s.ranges.resize(n);
	s.valid.resize(n);
	s.sensorPose = obs.sensorPose;
	s.maxRange = obs.maxRange;
	// MRPT's convention: beam i of N spans [-aperture/2, +aperture/2]; reversed if !rightToLeft.
	const double a0 = -0.5 * obs.aperture;
	const double da = n > 1 ? obs.aperture / double(n - 1) : 0.0;
	for (std::size_t k = 0; k < n; ++k)
	{
		// Store in increasing-angle order whatever the scanning direction.
		const std::size_t i = obs.rightToLeft ? k : n - 1 - k;
		s.angles[k] = static_cast<float>(a0 + da * k);
		s.ranges[k] = obs.getScanRange(i);
		s.valid[k] = obs.getScanRangeValidity(i) && std::isfinite(s.ranges[k]) && s.ranges[k] > 0;
	}
	s.wrapsAround = obs.aperture > 2 * M_PI - 1.5 * da;
	return s;
}
}  // namespace spf::frontend
