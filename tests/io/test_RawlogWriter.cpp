#include <catch2/catch.hpp>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "libspf/core/Error.h"
#include "libspf/io/RawlogWriter.h"
#include "tests/support/TempPath.h"

namespace
{
namespace fs = std::filesystem;

mrpt::obs::CObservationOdometry odometryAt(double x)
{
	mrpt::obs::CObservationOdometry o;
	o.sensorLabel = "ODOMETRY";
	o.timestamp = mrpt::Clock::fromDouble(100 + x);
	o.odometry = mrpt::poses::CPose2D(x, 2 * x, 0.1 * x);
	return o;
}

std::string bytes(const std::string& path)
{
	std::ifstream f(path, std::ios::binary);
	return {std::istreambuf_iterator<char>(f), {}};
}
}  // namespace

TEST_CASE("RawlogWriter: the file appears under its name only once closed", "[io][rawlog]")
{
	const std::string path = spf::test::scratchPath("writer_") + "run.rawlog";
	{
		spf::RawlogWriter w(path);
		w.write(odometryAt(1));
		CHECK(fs::exists(path + ".partial"));
		CHECK_FALSE(fs::exists(path));
		w.close();
		CHECK(w.count() == 1);
	}
	CHECK(fs::exists(path));
	CHECK_FALSE(fs::exists(path + ".partial"));
}

TEST_CASE("RawlogWriter: an unfinished rawlog leaves no file behind", "[io][rawlog]")
{
	const std::string path = spf::test::scratchPath("writer_") + "abandoned.rawlog";
	{
		spf::RawlogWriter w(path);
		w.write(odometryAt(1));
	}  // e.g. an exception unwinds before close()
	CHECK_FALSE(fs::exists(path));
	CHECK_FALSE(fs::exists(path + ".partial"));
	CHECK_THROWS_AS(spf::RawlogWriter(spf::test::scratchPath("writer_") + "no/such/dir/x.rawlog"), spf::Error);
}

TEST_CASE("RawlogWriter: writes the bytes MRPT's own archive writes, in both rawlog layouts", "[io][rawlog]")
{
	// The observation-only layout and the action / sensory-frame layout.
	mrpt::obs::CActionCollection actions;
	mrpt::obs::CActionRobotMovement2D move;
	move.computeFromOdometry(mrpt::poses::CPose2D(0.5, 0, 0.1), mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
	actions.insert(move);
	mrpt::obs::CSensoryFrame sf;
	sf.insert(mrpt::obs::CObservationOdometry::Create(odometryAt(3)));

	const std::string ours = spf::test::scratchPath("writer_") + "ours.rawlog";
	const std::string reference = spf::test::scratchPath("writer_") + "reference.rawlog";
	{
		spf::RawlogWriter w(ours);
		w.write(odometryAt(1));
		w.write(odometryAt(2));
		w.write(actions);
		w.write(sf);
		w.close();
	}
	{
		mrpt::io::CFileGZOutputStream f;
		REQUIRE(f.open(reference, 1));
		auto arch = mrpt::serialization::archiveFrom(f);
		arch << odometryAt(1) << odometryAt(2) << actions << sf;
	}
	CHECK(bytes(ours) == bytes(reference));

	mrpt::io::CFileGZInputStream in(ours);
	auto arch = mrpt::serialization::archiveFrom(in);
	auto first = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(arch.ReadObject());
	REQUIRE(first);
	CHECK(first->odometry.x() == Approx(1.0));
}
