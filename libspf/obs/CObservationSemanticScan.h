#pragma once
// A semantic scan: 2D beams labelled pole / trunk / background, with the GPS fix of the
// same instant riding along. The fix travels inside this observation because MRPT's filter
// asks the map for one observation at a time: carried here, the map can weight GPS against
// the semantic hits of the very same particle in one call, identically in our own driver
// and in the stock pf-localization app (see docs/likelihood.md).

#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose3D.h>

#include <array>
#include <limits>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/geo/GeoOrigin.h"

namespace spf
{
struct SemanticBeam
{
	/** [m]: a return within the scan's maxRange, or kFreeSpace: no return within the front
	 * end's labelling range (the beam saw through; docs/likelihood.md, "Free space"). */
	float range = 0;
	float bearing = 0;	//!< [rad] in the sensor frame, counter-clockwise from +x
	LandmarkClass cls = LandmarkClass::Background;

	static constexpr float kFreeSpace = std::numeric_limits<float>::infinity();
	bool isFreeSpace() const { return range == kFreeSpace; }
};

/** A landmark the front-end detected (a trunk or post centre), for the point-landmark term. */
struct SemanticLandmark
{
	float x = 0, y = 0;	 //!< [m] in the ROBOT frame (x forward, y left)
	LandmarkClass cls = LandmarkClass::Background;	//!< Background = class unknown
};

class CObservationSemanticScan : public mrpt::obs::CObservation
{
	DEFINE_SERIALIZABLE(CObservationSemanticScan, spf)

   public:
	/** Only returns within maxRange; beams without a return are not stored. */
	std::vector<SemanticBeam> beams;
	mrpt::poses::CPose3D sensorPose;  //!< the sensor on the robot
	float maxRange = 5.0f;	//!< [m]
	/** Detected landmark centres (may be empty: the beams are the paper's observation). */
	std::vector<SemanticLandmark> landmarks;

	/** The GPS fix of the same instant, if any. */
	bool hasGps = false;
	GeodeticPoint gps;
	double gpsSigma = 0;  //!< stated 1-sigma per horizontal axis [m]

	/** Number of beams of each class, indexed by classIndex(). */
	std::array<std::size_t, kNumClasses> beamCountByClass() const;

	void getSensorPose(mrpt::poses::CPose3D& out) const override { out = sensorPose; }
	void setSensorPose(const mrpt::poses::CPose3D& p) override { sensorPose = p; }
	void getDescriptionAsText(std::ostream& o) const override;
};
}  // namespace spf
