#include <catch2/catch.hpp>

#include <fstream>

#include "SyntheticDataset.h"
#include "libspf/core/Error.h"
#include "libspf/io/LidarCsv.h"
#include "tests/support/TempPath.h"

using namespace spf::test;

namespace
{
std::string lidarPath(const std::string& name)
{
	fs::create_directories(spf::test::scratchPath("synthetic/lidar_unit"));
	return spf::test::scratchPath("synthetic/lidar_unit/") + name;
}

std::string errorOf(const std::string& path)
{
	try
	{
		spf::readLidarCsv(path);
	}
	catch (const spf::Error& e)
	{
		return e.what();
	}
	return "";
}

// Writes a full scan, then lets `edit` change its lines.
std::string editedScan(const std::string& name, const std::function<void(std::vector<std::string>&)>& edit)
{
	const auto path = lidarPath(name);
	writeLidarCsv(path);
	std::ifstream in(path);
	std::vector<std::string> lines;
	for (std::string l; std::getline(in, l);) lines.push_back(l);
	in.close();
	edit(lines);
	std::ofstream out(path);
	for (const auto& l : lines) out << l << "\n";
	return path;
}
}  // namespace

TEST_CASE("LiDAR CSV: header, beams, no-return and NaN ranges", "[io]")
{
	const auto path = lidarPath("good.csv");
	writeLidarCsv(path);
	const auto s = spf::readLidarCsv(path);
	CHECK(s.ranges.size() == kBeams);
	CHECK(s.angleMin == Approx(kAngleMin));
	CHECK(s.angleIncrement == Approx(kAngleInc));
	CHECK(s.rangeMin == Approx(0.3));
	CHECK(s.rangeMax == Approx(50.0));
	CHECK(s.scanTime == Approx(0.0333333));
	CHECK(s.ranges[0] == 51.0f);
	CHECK(s.ranges[1] == Approx(1.01));
	CHECK(std::isnan(s.ranges[7]));
	CHECK(s.nonFiniteRanges == 1);
	CHECK(s.intensities.empty());
}

TEST_CASE("LiDAR CSV: bad files are reported with file and line", "[io]")
{
	CHECK(errorOf(lidarPath("missing.csv")).find("missing.csv: cannot open") != std::string::npos);

	// Truncated: the table stops at beam 500 (line 9 is beam 0).
	auto truncated = editedScan("truncated.csv", [](auto& l) { l.resize(8 + 500); });
	CHECK(errorOf(truncated).find("truncated.csv:508: truncated scan") != std::string::npos);

	// Cut in the middle of a line.
	auto cut = editedScan("cut.csv", [](auto& l) {
		l.resize(8 + 700);
		l.back() = "699,4.06";
	});
	CHECK(errorOf(cut).find("cut.csv:708:") != std::string::npos);

	auto garbage = editedScan("garbage.csv", [](auto& l) { l[20] = "12,0.071192549,abc,"; });
	CHECK(errorOf(garbage).find("garbage.csv:21: range_m: not a number") != std::string::npos);

	auto badAngle = editedScan("badangle.csv", [](auto& l) { l[20] = "12,nan,1.0,"; });
	CHECK(errorOf(badAngle).find("badangle.csv:21: angle_rad: non-finite") != std::string::npos);

	auto skipped = editedScan("skipped.csv", [](auto& l) { l.erase(l.begin() + 30); });
	CHECK(errorOf(skipped).find("skipped.csv:31: beam_index 23 out of sequence") != std::string::npos);

	auto noKey = editedScan("nokey.csv", [](auto& l) { l.erase(l.begin() + 6); });
	CHECK(errorOf(noKey).find("missing header key 'range_max_m'") != std::string::npos);

	auto headerOnly = editedScan("headeronly.csv", [](auto& l) { l.resize(8); });
	CHECK(errorOf(headerOnly).find("no beams") != std::string::npos);

	auto empty = editedScan("empty.csv", [](auto& l) { l.clear(); });
	CHECK(errorOf(empty).find("empty.csv: no beam table") != std::string::npos);
}
