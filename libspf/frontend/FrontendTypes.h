#pragma once
// Vocabulary of the semantic front-end: landmarks detected around the robot (bird's-eye view)
// and the labelled beams that become one semantic scan.

#include <mrpt/poses/CPose3D.h>

#include <optional>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/obs/CObservationSemanticScan.h"

namespace spf::frontend
{
/** A landmark detected by a front-end, as a point on the ground plane (BEV).
 * Frame: the robot (base) frame unless a function says otherwise; x forward, y left [m]. */
struct BevLandmark
{
	double x = 0, y = 0;
	/** Class, or empty when the detector could not tell trunk from pole
	 * (see MapLandmarkClassifier / resolveUnknownClasses). */
	std::optional<LandmarkClass> cls;
	double radius = 0;	//!< measured radius [m] (0 when not measured)
	int numPoints = 0;	//!< LiDAR points (or mask pixels) behind the detection
	double score = 1;  //!< detector confidence in [0,1]
};

/** The front-end's result for one frame: the content of a CObservationSemanticScan
 * (beams: bearing in the sensor frame, CCW rad; range [m]). */
struct SemanticScanData
{
	std::vector<SemanticBeam> beams;
	mrpt::poses::CPose3D sensorPose;  //!< the LiDAR on the robot
	float maxRange = 5;
	std::size_t numSemantic() const;
	/** Copies beams, sensor pose and max range into an observation (GPS fields untouched). */
	void fillObservation(CObservationSemanticScan& obs) const;
};

}  // namespace spf::frontend
