#pragma once
// One 2D LiDAR scan stored as CSV (the dataset-folder layout): `# key,value` header lines
// (angle_min_rad, angle_max_rad, angle_increment_rad, range_min_m, range_max_m, and optionally
// time_increment_s, scan_time_s), then a table `beam_index,angle_rad,range_m,intensity`
// (intensity may be empty). A range of nan/inf (REP 117) is an invalid beam, not an error. Angles are counter-clockwise, x forward, y left.

#include <string>
#include <vector>

namespace spf
{
struct LidarScanCsv
{
	double angleMin = 0, angleMax = 0, angleIncrement = 0;
	double timeIncrement = 0, scanTime = 0;
	double rangeMin = 0, rangeMax = 0;
	std::vector<float> ranges;	//!< raw values as written (no-return = beyond rangeMax; NaN/inf = NaN)
	std::size_t nonFiniteRanges = 0;  //!< beams written as nan/inf (REP 117: no valid measurement)
	std::vector<float> intensities;	 //!< empty unless every beam has one
	/** Angle of beam i [rad]. */
	double angle(std::size_t i) const { return angleMin + double(i) * angleIncrement; }
};

/** Reads and validates a scan file. Throws spf::Error naming the file and line for: a missing
 * or unreadable file, a missing header key, a malformed line, non-finite header values, angles or intensities, beam indices
 * out of sequence, beam angles not matching angle_min + i * increment, and a truncated table
 * (the last beam more than one increment short of angle_max). */
LidarScanCsv readLidarCsv(const std::string& path);
}  // namespace spf
