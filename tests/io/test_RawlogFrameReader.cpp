#include <catch2/catch.hpp>

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <fstream>
#include <iterator>

#include "libspf/core/Error.h"
#include "libspf/io/RawlogFrameReader.h"
#include "tests/support/TempPath.h"

namespace
{
std::string tempPath(const std::string& name) { return spf::test::scratchPath("rawlogreader_") + name; }

mrpt::Clock::time_point at(double t) { return mrpt::Clock::fromDouble(t); }

mrpt::obs::CObservation2DRangeScan::Ptr scanAt(double t)
{
	auto s = mrpt::obs::CObservation2DRangeScan::Create();
	s->sensorLabel = "LIDAR";
	s->timestamp = at(t);
	s->resizeScan(3);
	for (int i = 0; i < 3; ++i)
	{
		s->setScanRange(i, 1.0f + i);
		s->setScanRangeValidity(i, true);
	}
	return s;
}

mrpt::obs::CObservationOdometry::Ptr odoAt(double t, double x)
{
	auto o = mrpt::obs::CObservationOdometry::Create();
	o->sensorLabel = "ODOMETRY";
	o->timestamp = at(t);
	o->odometry = mrpt::poses::CPose2D(x, 0, 0);
	return o;
}
}  // namespace

TEST_CASE("rawlog frames: observations grouped by timestamp", "[io]")
{
	const auto path = tempPath("frames.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		arch << *scanAt(1e9) << *odoAt(1e9, 0.0);
		auto gps = mrpt::obs::CObservationGPS::Create();
		gps->sensorLabel = "GPS";
		gps->timestamp = at(1e9);
		arch << *gps;
		arch << *scanAt(1e9 + 0.25) << *odoAt(1e9 + 0.25, 0.5);
		arch << *odoAt(1e9 + 0.5, 1.0);
	}
	spf::RawlogFrameReader reader(path);
	spf::RawlogFrame f;
	REQUIRE(reader.next(f));
	CHECK(f.stamp() == Approx(1e9));
	CHECK(f.scan);
	CHECK(f.odometry);
	CHECK(f.gps);
	REQUIRE(reader.next(f));
	CHECK(f.stamp() == Approx(1e9 + 0.25));
	CHECK(f.scan);
	REQUIRE(f.odometry);
	CHECK(f.odometry->odometry.x() == Approx(0.5));
	CHECK_FALSE(f.gps);
	REQUIRE(reader.next(f));
	CHECK_FALSE(f.scan);
	CHECK(f.odometry->odometry.x() == Approx(1.0));
	CHECK_FALSE(reader.next(f));
	CHECK(spf::readRawlogFrames(path).size() == 3);
}

TEST_CASE("rawlog frames: action / sensory-frame layout", "[io]")
{
	const auto path = tempPath("sf.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		for (int k = 0; k < 2; ++k)
		{
			mrpt::obs::CActionCollection acts;
			mrpt::obs::CSensoryFrame sf;
			sf.insert(scanAt(10 + k));
			sf.insert(odoAt(10 + k, k));
			arch << acts << sf;
		}
	}
	const auto frames = spf::readRawlogFrames(path);
	REQUIRE(frames.size() == 2);
	CHECK(frames[1].scan);
	CHECK(frames[1].odometry->odometry.x() == Approx(1.0));
}

TEST_CASE("rawlog frames: missing, truncated and timestamp-less files are errors", "[io]")
{
	CHECK_THROWS_AS(spf::RawlogFrameReader(tempPath("missing.rawlog")), spf::Error);
	const auto good = tempPath("good_plain.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(good);
		auto arch = mrpt::serialization::archiveFrom(out);
		for (int k = 0; k < 20; ++k) arch << *scanAt(5 + k);
	}
	// Cut the (gz) file in the middle.
	std::ifstream in(good, std::ios::binary);
	std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
	const auto cut = tempPath("truncated.rawlog");
	std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
	try
	{
		spf::readRawlogFrames(cut);
		FAIL("expected an error for a truncated rawlog");
	}
	catch (const spf::Error& e)
	{
		CHECK(std::string(e.what()).find("truncated.rawlog") != std::string::npos);
	}

	const auto noStamp = tempPath("nostamp.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(noStamp);
		auto arch = mrpt::serialization::archiveFrom(out);
		auto s = scanAt(1);
		s->timestamp = INVALID_TIMESTAMP;
		arch << *s;
	}
	CHECK_THROWS_AS(spf::readRawlogFrames(noStamp), spf::Error);
}
