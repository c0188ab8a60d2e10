#pragma once
// TUM trajectory files: one pose a line, `t tx ty tz qx qy qz qw`, single spaces,
// `#` comments. The format every trajectory of the product is written in and read from.

#include <string>
#include <vector>

namespace spf
{
struct TumPose
{
	double t = 0;  //!< seconds
	double x = 0, y = 0, z = 0;
	double qx = 0, qy = 0, qz = 0, qw = 1;

	/** A planar pose: position (x, y), heading yaw [rad] about +z. */
	static TumPose planar(double t, double x, double y, double yaw);
	/** Heading about +z of the orientation (quaternion need not be normalised). */
	double yaw() const;
};

/** Reads a TUM file. Throws spf::Error naming the file and line for anything malformed:
 * not exactly 8 columns, a non-numeric, hexadecimal or non-finite value, a position beyond
 * 1e7 m, a zero quaternion, a timestamp earlier than the previous line's (shuffled lines). */
std::vector<TumPose> readTum(const std::string& path);

/** Writes a TUM file (optionally with `#` comment lines first), atomically (AtomicFile).
 * Throws spf::Error if the file cannot be written completely. */
void writeTum(
	const std::string& path, const std::vector<TumPose>& poses,
	const std::vector<std::string>& comments = {});
}  // namespace spf
