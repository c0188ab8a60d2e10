#include "libspf/io/LidarCsv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>

#include "libspf/core/Error.h"
#include "libspf/io/CsvText.h"

namespace spf
{
namespace
{
constexpr double kMaxBeams = 1e6;
}  // namespace

namespace
{
// Beam angles are printed to 1e-9 rad from single-precision sums: allow far less than one
// increment (0.0058 rad on the reference scanner) but more than float round-off.
constexpr double kAngleTolerance = 1e-4;

/** "PATH:LINE: ", the prefix of an error on a line. */
std::string lineRef(const std::string& path, std::size_t lineNo) { return path + ":" + std::to_string(lineNo) + ": "; }

/** A `# key,value` line into `header`. */
void readHeaderLine(const std::string& line, const std::string& where, std::map<std::string, double>& header,
	std::vector<std::string>& fields)
{
	csv::split(line.substr(1), fields);
	if (fields.size() != 2) throw Error(where + "expected '# key,value'");
	const std::string key = csv::trim(fields[0]);
	header[key] = csv::parseDouble(fields[1], where + "header '" + key + "'");
}

void checkTableHeader(const std::string& line, const std::string& where, std::vector<std::string>& fields)
{
	csv::split(line, fields);
	if (fields.size() < 3 || csv::trim(fields[0]) != "beam_index" || csv::trim(fields[1]) != "angle_rad" ||
		csv::trim(fields[2]) != "range_m")
		throw Error(where + "expected the table header 'beam_index,angle_rad,range_m,intensity'");
}

/** The scan's angles and ranges from the header keys, validated; reserves its beams. */
void setScanGeometry(const std::string& path, const std::map<std::string, double>& header, LidarScanCsv& scan)
{
	auto need = [&](const char* key) {
		auto it = header.find(key);
		if (it == header.end()) throw Error(path + ": missing header key '" + std::string(key) + "'");
		return it->second;
	};
	scan.angleMin = need("angle_min_rad");
	scan.angleMax = need("angle_max_rad");
	scan.angleIncrement = need("angle_increment_rad");
	scan.rangeMin = need("range_min_m");
	scan.rangeMax = need("range_max_m");
	if (header.count("time_increment_s")) scan.timeIncrement = header.at("time_increment_s");
	if (header.count("scan_time_s")) scan.scanTime = header.at("scan_time_s");
	if (!(scan.angleIncrement > 0)) throw Error(path + ": angle_increment_rad must be > 0");
	if (!(scan.angleMax > scan.angleMin)) throw Error(path + ": angle_max_rad must exceed angle_min_rad");
	if (!(scan.rangeMin >= 0 && scan.rangeMax > scan.rangeMin))
		throw Error(path + ": need 0 <= range_min_m < range_max_m");
	const double beams = (scan.angleMax - scan.angleMin) / scan.angleIncrement + 1.0;
	// A 2D LiDAR has at most tens of thousands of beams (0.001 deg steps over 360 deg
	// would be 360 000): more is a corrupt header, refused before reserving for it.
	if (!(beams <= kMaxBeams))
		throw Error(path + ": angle_min_rad..angle_max_rad in steps of angle_increment_rad " +
					std::to_string(scan.angleIncrement) + " gives " + std::to_string(beams) +
					" beams (more than " + std::to_string(kMaxBeams) + ")");
	scan.ranges.reserve(static_cast<std::size_t>(beams) + 1);
}

/** One beam-table line appended to `scan`; a beam without intensity clears intensitiesComplete. */
void readBeam(const std::vector<std::string_view>& views, const std::string& path, std::size_t lineNo,
	LidarScanCsv& scan, bool& intensitiesComplete)
{
	auto where = [&] { return lineRef(path, lineNo); };
	if (views.size() != 3 && views.size() != 4)
		throw Error(where() + "expected 'beam_index,angle_rad,range_m[,intensity]', found " +
					std::to_string(views.size()) + " fields");
	const double index = csv::parseDouble(views[0], [&] { return where() + "beam_index"; });
	const double angle = csv::parseDouble(views[1], [&] { return where() + "angle_rad"; });
	// Non-finite ranges are ROS's way (REP 117) of saying "no valid measurement": a beam
	// that is invalid, not a broken file. They are counted and kept as NaN.
	double range = 0;
	try
	{
		range = csv::parseDouble(views[2], [&] { return where() + "range_m"; });
	}
	catch (const csv::NonFiniteError&)
	{
		range = std::numeric_limits<double>::quiet_NaN();
		++scan.nonFiniteRanges;
	}
	const std::size_t i = scan.ranges.size();
	if (index != double(i))
		throw Error(where() + "beam_index " + std::string(csv::trimView(views[0])) + " out of sequence (expected " +
					std::to_string(i) + ")");
	if (std::abs(angle - scan.angle(i)) > kAngleTolerance)
		throw Error(where() + "angle_rad " + std::string(csv::trimView(views[1])) +
					" does not match angle_min + index * increment");
	if (range < 0) throw Error(where() + "negative range");
	scan.ranges.push_back(static_cast<float>(range));
	if (views.size() == 4 && !csv::trimView(views[3]).empty())
		scan.intensities.push_back(
			static_cast<float>(csv::parseDouble(views[3], [&] { return where() + "intensity"; })));
	else
		intensitiesComplete = false;
}

/** The table must reach angle_max (within one increment) and not go beyond it. */
void checkBeamCount(const std::string& path, std::size_t lastLine, const LidarScanCsv& scan)
{
	if (scan.ranges.empty()) throw Error(path + ": no beams (truncated file)");
	const double lastAngle = scan.angle(scan.ranges.size() - 1);
	if (scan.angleMax - lastAngle >= scan.angleIncrement - kAngleTolerance)
		throw Error(lineRef(path, lastLine) + "truncated scan: " + std::to_string(scan.ranges.size()) +
					" beams end at " + std::to_string(lastAngle) + " rad, angle_max_rad is " +
					std::to_string(scan.angleMax));
	if (lastAngle > scan.angleMax + kAngleTolerance)
		throw Error(path + ": more beams than angle_min..angle_max allows");
}
}  // namespace

LidarScanCsv readLidarCsv(const std::string& path)
{
	std::ifstream in(path);
	if (!in) throw Error(path + ": cannot open LiDAR scan file");

	LidarScanCsv scan;
	std::map<std::string, double> header;
	std::string line;
	std::size_t lineNo = 0;
	bool sawTableHeader = false;
	bool intensitiesComplete = true;
	std::vector<std::string> fields;
	std::vector<std::string_view> views;
	while (std::getline(in, line))
	{
		++lineNo;
		csv::stripCr(line);
		if (line.empty()) continue;
		if (line[0] == '#')
		{
			if (sawTableHeader) throw Error(lineRef(path, lineNo) + "header line after the beam table");
			readHeaderLine(line, lineRef(path, lineNo), header, fields);
		}
		else if (!sawTableHeader)
		{
			checkTableHeader(line, lineRef(path, lineNo), fields);
			sawTableHeader = true;
			setScanGeometry(path, header, scan);
		}
		else
		{
			csv::splitViews(line, views);
			readBeam(views, path, lineNo, scan, intensitiesComplete);
		}
	}
	if (in.bad()) throw Error(path + ": read error");
	if (!sawTableHeader) throw Error(path + ": no beam table (empty or truncated file)");
	checkBeamCount(path, lineNo, scan);
	if (!intensitiesComplete) scan.intensities.clear();
	return scan;
}
}  // namespace spf
