#pragma once
// The dataset-folder layout: DIR/data.csv, one row per frame, plus one LiDAR CSV per frame
// and optional colour / depth / instance-mask PNGs (paths relative to DIR).
//
// Required columns: index, lidar_csv, latitude, longitude, odom_pos_x, odom_pos_y,
// odom_orient_x, odom_orient_y, odom_orient_z, odom_orient_w.
// Optional columns: timestamp [s], altitude [m], odom_pos_z, rgb_image, depth_image,
// mask_image, master_topic (and any others, ignored); gps_latitude, gps_longitude,
// gps_altitude, gps_sigma (all four or none): a recorded fix given to the filter as it is
// (e.g. from a bag's GPS topic), gps_sigma < 0 = accuracy not stated.
//
// Problems of a single row (malformed line, non-finite or invalid value) are either fatal
// (strict mode: spf::Error "data.csv:LINE: ...") or collected, so that the caller can skip
// the frame and count it. Problems of the whole file (missing folder / file / column, no
// frames) are always fatal.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"

namespace spf
{
/** Why a frame was not imported (in --skip-bad mode). */
enum class SkipReason
{
	MalformedLine,
	NonFiniteValue,
	InvalidValue,
	MissingLidar,
	BadLidar,
	BadImage,
	BadMask
};
const char* toString(SkipReason r);

struct FrameProblem
{
	std::size_t line = 0;  //!< line of data.csv (1-based)
	std::string frame;	//!< the index column as written ("" if unreadable)
	SkipReason reason = SkipReason::MalformedLine;
	std::string message;  //!< full message, naming file and line
};

struct DatasetFrame
{
	std::size_t line = 0;  //!< line of data.csv (1-based)
	long long index = 0;
	std::optional<double> timestamp;  //!< [s], only with a `timestamp` column
	GeodeticPoint rtk;	//!< height = the `altitude` column, else 0
	bool hasAltitude = false;
	/** The recorded fix for the filter (gps_* columns), and its stated 1-sigma [m] (< 0: not stated). */
	std::optional<GeodeticPoint> recordedGps;
	double recordedGpsSigma = -1;
	double odomX = 0, odomY = 0, odomZ = 0;
	double odomQx = 0, odomQy = 0, odomQz = 0, odomQw = 1;
	/** Absolute paths; image paths empty when their column is absent. maskPath is the
	 * mask_image column, else DIR/masks/mask_<index, 5 digits>.png (which may not exist). */
	std::string lidarPath, rgbPath, depthPath, maskPath;
	/** Heading [rad] of the odometry orientation (yaw of the quaternion). */
	double odomYaw() const;
};

/** Heading [rad] of an orientation quaternion (its yaw; what DatasetFrame::odomYaw reads). */
double quaternionYaw(double qx, double qy, double qz, double qw);

/** (qz, qw) of a rotation about the vertical whose quaternionYaw(0, 0, qz, qw) is exactly
 * `yaw` (a double): sin(yaw/2), cos(yaw/2) moved by a few units in the last place where the
 * plain values would read back one off, so that a heading written to data.csv (or an Odometry
 * message) and read back is the same number (except within a few 1e-16 rad of +-90 deg, where
 * 1 - 2 qz^2 cannot be 0: one unit in the last place off). Within 1e-9 of a unit quaternion. */
std::array<double, 2> yawQuaternion(double yaw);

class DatasetReader
{
   public:
	/** Reads DIR/data.csv. strict: the first row problem throws; else it is collected. */
	DatasetReader(const std::string& dir, bool strict);

	const std::string& dir() const { return m_dir; }
	const std::string& csvPath() const { return m_csv; }
	const std::vector<DatasetFrame>& frames() const { return m_frames; }
	const std::vector<FrameProblem>& problems() const { return m_problems; }
	std::size_t rowCount() const { return m_rows; }
	bool hasTimestampColumn() const { return m_hasTimestamp; }
	bool hasImageColumns() const { return m_hasImages; }
	bool hasRecordedGps() const { return m_hasRecordedGps; }

   private:
	std::string m_dir, m_csv;
	std::vector<DatasetFrame> m_frames;
	std::vector<FrameProblem> m_problems;
	std::size_t m_rows = 0;
	bool m_hasTimestamp = false, m_hasImages = false, m_hasRecordedGps = false;
};
}  // namespace spf
