#include "libspf/io/DatasetReader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"
#include "libspf/io/CsvText.h"

namespace spf
{
namespace fs = std::filesystem;

const char* toString(SkipReason r)
{
	switch (r)
	{
		case SkipReason::MalformedLine: return "malformed line";
		case SkipReason::NonFiniteValue: return "non-finite value";
		case SkipReason::InvalidValue: return "invalid value";
		case SkipReason::MissingLidar: return "missing LiDAR file";
		case SkipReason::BadLidar: return "bad LiDAR file";
		case SkipReason::BadImage: return "bad image";
		case SkipReason::BadMask: return "bad instance mask";
	}
	return "?";
}

double quaternionYaw(double qx, double qy, double qz, double qw)
{
	return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

double DatasetFrame::odomYaw() const { return quaternionYaw(odomQx, odomQy, odomQz, odomQw); }

namespace
{
double yawOf(double z, double w) { return quaternionYaw(0, 0, z, w); }

// A w within 1e-9 (relative) of w0 with yawOf(z, w) == yaw, if there is one: bisection on the
// (monotone up to round-off) yaw as a function of w, then a scan of the last places around it.
std::optional<double> solveW(double z, double w0, double yaw)
{
	double lo = w0 - 1e-9 * std::abs(w0) - 1e-300, hi = w0 + 1e-9 * std::abs(w0) + 1e-300;
	double flo = yawOf(z, lo) - yaw;
	const double fhi = yawOf(z, hi) - yaw;
	if (flo == 0) return lo;
	if (fhi == 0) return hi;
	if ((flo > 0) == (fhi > 0)) return std::nullopt;
	for (;;)
	{
		const double mid = 0.5 * (lo + hi);
		if (mid == lo || mid == hi) break;
		const double f = yawOf(z, mid) - yaw;
		if (f == 0) return mid;
		if ((f > 0) == (flo > 0)) lo = mid, flo = f;
		else hi = mid;
	}
	double w = lo;
	for (int i = 0; i < 32; ++i) w = std::nextafter(w, -HUGE_VAL);
	for (int i = 0; i < 64; ++i, w = std::nextafter(w, HUGE_VAL))
		if (yawOf(z, w) == yaw) return w;
	return std::nullopt;
}
}  // namespace

std::array<double, 2> yawQuaternion(double yaw)
{
	const double z0 = std::sin(0.5 * yaw), w0 = std::cos(0.5 * yaw);
	if (yawOf(z0, w0) == yaw || !std::isfinite(yaw)) return {z0, w0};
	for (int k = 0; k <= 256; ++k)	// z0, z0 + 1 ulp, z0 - 1 ulp, z0 + 2 ulp, ...
	{
		const int offset = (k + 1) / 2 * (k % 2 ? 1 : -1);
		double z = z0;
		for (int i = 0; i < std::abs(offset); ++i) z = std::nextafter(z, offset > 0 ? HUGE_VAL : -HUGE_VAL);
		if (const auto w = solveW(z, w0, yaw)) return {z, *w};
	}
	return {z0, w0};  // none near: the plain values (one unit in the last place off)
}

namespace
{
// A row problem with its category, thrown inside the row parser and caught per row.
struct RowError
{
	SkipReason reason;
	std::string message;
};

const char* const kRequired[] = {"index",		  "lidar_csv",	   "latitude",		"longitude",
								 "odom_pos_x",	  "odom_pos_y",	   "odom_orient_x", "odom_orient_y",
								 "odom_orient_z", "odom_orient_w"};

std::string resolve(const std::string& dir, const std::string& rel)
{
	return fs::path(rel).is_absolute() ? rel : (fs::path(dir) / rel).string();
}
}  // namespace

namespace
{
// data.csv's header: the column of each name (-1: an optional column that is absent).
struct CsvColumns
{
	std::map<std::string, std::size_t> col;
	std::vector<std::string> names;
	long timestamp = -1, alt = -1, z = -1, rgb = -1, depth = -1, mask = -1;
	long gpsLat = -1, gpsLon = -1, gpsAlt = -1, gpsSigma = -1;

	std::size_t count() const { return names.size(); }
	bool recordedGps() const { return gpsLat >= 0; }  // all four or none (checked)
};

// Reads the header line (after blank lines); `lineNo` is then its line number.
CsvColumns readHeader(std::istream& in, const std::string& csvPath, std::size_t& lineNo)
{
	std::string line;
	std::vector<std::string> fields;
	// Header: skip blank lines before it.
	while (std::getline(in, line))
	{
		++lineNo;
		csv::stripCr(line);
		if (!csv::trim(line).empty()) break;
	}
	if (csv::trim(line).empty()) throw Error(csvPath + ": empty file (no header line)");
	// A UTF-8 byte-order mark, as spreadsheet programs write it, is not part of the first name.
	if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
	csv::split(line, fields);
	CsvColumns h;
	for (std::size_t i = 0; i < fields.size(); ++i)
	{
		const std::string name = csv::trim(fields[i]);
		h.names.push_back(name);
		if (!h.col.emplace(name, i).second)
			throw Error(csvPath + ":" + std::to_string(lineNo) + ": duplicate column '" + name + "'");
	}
	for (const char* name : kRequired)
		if (!h.col.count(name))
			throw Error(csvPath + ":" + std::to_string(lineNo) + ": missing column '" + std::string(name) + "'");
	auto optCol = [&](const char* name) -> long { return h.col.count(name) ? long(h.col.at(name)) : -1; };
	h.timestamp = optCol("timestamp"), h.alt = optCol("altitude"), h.z = optCol("odom_pos_z");
	h.rgb = optCol("rgb_image"), h.depth = optCol("depth_image"), h.mask = optCol("mask_image");
	h.gpsLat = optCol("gps_latitude"), h.gpsLon = optCol("gps_longitude"), h.gpsAlt = optCol("gps_altitude");
	h.gpsSigma = optCol("gps_sigma");
	const int gpsColumns = (h.gpsLat >= 0) + (h.gpsLon >= 0) + (h.gpsAlt >= 0) + (h.gpsSigma >= 0);
	if (gpsColumns != 0 && gpsColumns != 4)
		throw Error(csvPath + ":" + std::to_string(lineNo) +
					": a recorded GPS needs all of gps_latitude, gps_longitude, gps_altitude, gps_sigma");
	return h;
}

// The fields of one data row, read by column; a bad value throws a RowError of its category.
struct RowFields
{
	const std::vector<std::string>& fields;
	const CsvColumns& h;
	const std::string& where;

	double num(std::size_t c) const
	{
		try
		{
			return csv::parseDouble(fields[c], where + ": column '" + h.names[c] + "'");
		}
		catch (const csv::NonFiniteError& e)
		{
			throw RowError{SkipReason::NonFiniteValue, e.what()};
		}
		catch (const Error& e)
		{
			throw RowError{SkipReason::MalformedLine, e.what()};
		}
	}
	double num(long c) const { return num(std::size_t(c)); }
	double named(const char* name) const { return num(h.col.at(name)); }
	[[noreturn]] void invalid(const std::string& what) const { throw RowError{SkipReason::InvalidValue, where + ": " + what}; }
};

void readIndexAndTime(const RowFields& r, DatasetFrame& f)
{
	const double index = r.named("index");
	// (an index beyond 10^12 frames overflows the synthesised timestamps)
	if (index != std::floor(index) || index < 0 || index > 1e12) r.invalid("index must be an integer in [0, 10^12]");
	f.index = static_cast<long long>(index);
	if (r.h.timestamp >= 0)
	{
		f.timestamp = r.num(r.h.timestamp);
		if (*f.timestamp <= 0) r.invalid("timestamp must be > 0 s");
	}
}

/** The RTK position (the ground truth) and, if data.csv has its columns, the recorded GPS fix. */
void readFixes(const RowFields& r, DatasetFrame& f)
{
	const CsvColumns& h = r.h;
	f.rtk.lat_deg = r.named("latitude");
	f.rtk.lon_deg = r.named("longitude");
	if (std::abs(f.rtk.lat_deg) > 90 || std::abs(f.rtk.lon_deg) > 180) r.invalid("latitude/longitude out of range");
	if (h.alt >= 0)
	{
		f.rtk.height_m = r.num(h.alt);
		f.hasAltitude = true;
	}
	if (h.recordedGps())
	{
		GeodeticPoint g{r.num(h.gpsLat), r.num(h.gpsLon), r.num(h.gpsAlt)};
		if (std::abs(g.lat_deg) > 90 || std::abs(g.lon_deg) > 180) r.invalid("gps_latitude/gps_longitude out of range");
		f.recordedGps = g;
		f.recordedGpsSigma = r.num(h.gpsSigma);
	}
}

/** The odometry's position, checked with the RTK altitude (that order: the first problem of a
 * row is the one reported), then its orientation. */
void readOdometry(const RowFields& r, DatasetFrame& f)
{
	f.odomX = r.named("odom_pos_x");
	f.odomY = r.named("odom_pos_y");
	if (r.h.z >= 0) f.odomZ = r.num(r.h.z);
	// Dead-reckoned metres: a robot never drives 1000 km in one recording.
	if (std::abs(f.odomX) > 1e6 || std::abs(f.odomY) > 1e6 || std::abs(f.odomZ) > 1e6)
		r.invalid("odometry position beyond 1000 km");
	if (r.h.alt >= 0 && (f.rtk.height_m < -1000 || f.rtk.height_m > 10000))
		r.invalid("altitude " + std::to_string(f.rtk.height_m) + " m out of range [-1000, 10000]");
	f.odomQx = r.named("odom_orient_x");
	f.odomQy = r.named("odom_orient_y");
	f.odomQz = r.named("odom_orient_z");
	f.odomQw = r.named("odom_orient_w");
	const double qn = std::sqrt(f.odomQx * f.odomQx + f.odomQy * f.odomQy + f.odomQz * f.odomQz + f.odomQw * f.odomQw);
	if (std::abs(qn - 1.0) > 1e-3) r.invalid("odometry quaternion not normalised (norm " + std::to_string(qn) + ")");
}

/** The LiDAR file (required) and the optional images, relative to the dataset folder; the mask
 * defaults to masks/mask_<index>.png. */
void readFilePaths(const RowFields& r, const std::string& dir, DatasetFrame& f)
{
	const CsvColumns& h = r.h;
	const auto& fields = r.fields;
	const std::string lidar = csv::trim(fields[h.col.at("lidar_csv")]);
	if (lidar.empty()) throw RowError{SkipReason::MalformedLine, r.where + ": empty lidar_csv"};
	f.lidarPath = resolve(dir, lidar);
	if (h.rgb >= 0 && !csv::trim(fields[h.rgb]).empty()) f.rgbPath = resolve(dir, csv::trim(fields[h.rgb]));
	if (h.depth >= 0 && !csv::trim(fields[h.depth]).empty())
		f.depthPath = resolve(dir, csv::trim(fields[h.depth]));
	if (h.mask >= 0 && !csv::trim(fields[h.mask]).empty())
		f.maskPath = resolve(dir, csv::trim(fields[h.mask]));
	else
	{
		char name[64];
		std::snprintf(name, sizeof(name), "masks/mask_%05lld.png", f.index);
		f.maskPath = resolve(dir, name);
	}
}

// One data row (the monotonic index and time are the caller's checks). Throws RowError.
DatasetFrame parseRow(const std::vector<std::string>& fields, const CsvColumns& h, const std::string& where,
	std::size_t lineNo, const std::string& dir)
{
	if (fields.size() != h.count())
		throw RowError{
			SkipReason::MalformedLine, where + ": expected " + std::to_string(h.count()) + " fields, found " +
										   std::to_string(fields.size())};
	const RowFields r{fields, h, where};
	DatasetFrame f;
	f.line = lineNo;
	readIndexAndTime(r, f);
	readFixes(r, f);
	readOdometry(r, f);
	readFilePaths(r, dir, f);
	return f;
}
}  // namespace

DatasetReader::DatasetReader(const std::string& dir, bool strict) : m_dir(dir)
{
	if (!isDirectory(dir)) throw Error(dir + ": not a dataset folder (no such directory)");
	m_csv = (fs::path(dir) / "data.csv").string();
	if (!pathExists(m_csv)) throw Error(dir + ": no data.csv (empty or not a dataset folder)");
	std::ifstream in(m_csv);
	if (!in) throw Error(m_csv + ": cannot open");

	std::size_t lineNo = 0;
	const CsvColumns h = readHeader(in, m_csv, lineNo);
	m_hasRecordedGps = h.recordedGps();
	m_hasTimestamp = h.timestamp >= 0;
	m_hasImages = h.rgb >= 0 || h.depth >= 0;

	// Compared by value: m_frames reallocates as it grows.
	std::optional<DatasetFrame> last;
	std::string line;
	std::vector<std::string> fields;
	while (std::getline(in, line))
	{
		++lineNo;
		csv::stripCr(line);
		if (csv::trim(line).empty()) continue;
		++m_rows;
		const std::string where = m_csv + ":" + std::to_string(lineNo);
		csv::split(line, fields);
		const std::size_t indexCol = h.col.at("index");
		std::string frameName = fields.size() > indexCol ? csv::trim(fields[indexCol]) : "";
		try
		{
			DatasetFrame f = parseRow(fields, h, where, lineNo, dir);
			if (last && f.index <= last->index)
				throw RowError{SkipReason::InvalidValue, where + ": index " + std::to_string(f.index) +
															 " not increasing (previous frame " +
															 std::to_string(last->index) + ")"};
			if (last && f.timestamp && *f.timestamp <= *last->timestamp)
				throw RowError{SkipReason::InvalidValue, where + ": timestamp not increasing"};
			last = f;
			m_frames.push_back(std::move(f));
		}
		catch (const RowError& e)
		{
			if (strict) throw Error(e.message);
			m_problems.push_back({lineNo, frameName, e.reason, e.message});
		}
	}
	if (in.bad()) throw Error(m_csv + ": read error");
	if (m_rows == 0) throw Error(m_csv + ":" + std::to_string(lineNo) + ": no frames (header only)");
}
}  // namespace spf
