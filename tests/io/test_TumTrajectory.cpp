#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "libspf/core/Error.h"
#include "libspf/io/TumTrajectory.h"
#include "tests/support/TempPath.h"

namespace
{
std::string tempPath(const std::string& name) { return spf::test::scratchPath(name); }

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST_CASE("TUM: write then read gives the same poses", "[io]")
{
	std::vector<spf::TumPose> poses{
		spf::TumPose::planar(1.25, 3.0, -4.5, 0.3), spf::TumPose::planar(2.5, -1.0, 2.0, -2.9)};
	const auto path = tempPath("tum_roundtrip.tum");
	spf::writeTum(path, poses, {"test trajectory"});
	const auto back = spf::readTum(path);
	REQUIRE(back.size() == 2);
	CHECK(back[0].t == Approx(1.25));
	CHECK(back[1].x == Approx(-1.0));
	CHECK(back[0].yaw() == Approx(0.3).margin(1e-8));
	CHECK(back[1].yaw() == Approx(-2.9).margin(1e-8));
}

TEST_CASE("TUM: malformed lines are reported with file and line", "[io]")
{
	const auto path = tempPath("tum_bad.tum");
	writeText(path, "# header\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
	try
	{
		spf::readTum(path);
		FAIL("expected an error");
	}
	catch (const spf::Error& e)
	{
		CHECK(std::string(e.what()).find("tum_bad.tum:3") != std::string::npos);
	}
	writeText(path, "1 0 nan 0 0 0 0 1\n");
	CHECK_THROWS_AS(spf::readTum(path), spf::Error);
	CHECK_THROWS_AS(spf::readTum(tempPath("does_not_exist.tum")), spf::Error);
}
