#pragma once
// A 2D range scan as plain arrays (angle, range, validity per beam), independent of the
// scanner's layout: MRPT's centred aperture, or a dataset's own angle list.

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <vector>

#include "libspf/io/LidarCsv.h"

namespace spf::frontend
{
struct PlanarScan
{
	std::vector<float> angles;	//!< beam bearings in the sensor frame, CCW [rad], increasing
	std::vector<float> ranges;	//!< [m]
	std::vector<char> valid;  //!< 1 = a real return
	mrpt::poses::CPose3D sensorPose;  //!< the scanner on the robot
	float maxRange = 0;	 //!< the scanner's maximum range [m]
	/** True when the beams cover the full circle, so the last beam neighbours the first. */
	bool wrapsAround = false;

	std::size_t size() const { return ranges.size(); }
	/** Mean angular step between beams [rad]. */
	double angularStep() const;
	/** Throws spf::Error (naming `what`) on size mismatch, non-increasing angles, NaN ranges. */
	void validate(const char* what) const;
};

/** A scan file of the dataset layout (angles as written; beams outside [range_min,
 * range_max] or non-finite are invalid), sensor pose identity. */
PlanarScan toPlanarScan(const LidarScanCsv& csv);

/** Converts an MRPT scan (its angle convention, validity flags, sensor pose). */
PlanarScan toPlanarScan(const mrpt::obs::CObservation2DRangeScan& obs);

}  // namespace spf::frontend
