#include <catch2/catch.hpp>

#include <mrpt/math/CQuaternion.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>
#include <iomanip>
#include <random>
#include <vector>

#include "libspf/io/CsvText.h"
#include "libspf/io/DatasetReader.h"

TEST_CASE("Dataset frame: odometry yaw of a tilted quaternion", "[io]")
{
	// The robot leans (roll, pitch on a slope): the heading is still the quaternion's yaw.
	for (const double yaw : {-3.0, -1.2, 0.0, 0.4, 2.9})
	{
		INFO("yaw " << yaw);
		mrpt::math::CQuaternionDouble q;
		mrpt::poses::CPose3D(1, 2, 0, yaw, 0.08, -0.05).getAsQuaternion(q);
		spf::DatasetFrame f;
		f.odomQw = q.r();
		f.odomQx = q.x();
		f.odomQy = q.y();
		f.odomQz = q.z();
		CHECK(std::abs(std::remainder(f.odomYaw() - yaw, 2 * M_PI)) < 1e-12);
	}
}

TEST_CASE("yawQuaternion: a heading written as a quaternion reads back as the same double", "[io]")
{
	// sin/cos of half the yaw read back one unit in the last place off for about one heading in
	// five; the adjusted quaternion reads back exactly, and stays a unit quaternion to 1e-9.
	// (Not at +-90 deg to the last place: 1 - 2 qz^2 cannot be 0 there, one unit off.)
	std::mt19937_64 rng(7);
	std::uniform_real_distribution<double> u(-M_PI, M_PI);
	int plainOff = 0, off = 0;
	double worstNorm = 0;
	for (int i = 0; i < 20000; ++i)
	{
		const double yaw = i < 4 ? std::vector<double>{0.0, M_PI, -M_PI, 1e-300}[std::size_t(i)]
								 : u(rng) * (i % 3 == 0 ? 1e-4 : 1.0);
		plainOff += spf::quaternionYaw(0, 0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)) != yaw;
		const auto q = spf::yawQuaternion(yaw);
		if (spf::quaternionYaw(0, 0, q[0], q[1]) != yaw)
		{
			UNSCOPED_INFO("yaw " << std::setprecision(17) << yaw << " reads back as " << spf::quaternionYaw(0, 0, q[0], q[1]));
			++off;
		}
		worstNorm = std::max(worstNorm, std::abs(std::hypot(q[0], q[1]) - 1));
	}
	CHECK(plainOff > 1000);
	for (const double yaw : {M_PI / 2, -M_PI / 2})
	{
		const auto q = spf::yawQuaternion(yaw);
		CHECK(std::abs(spf::quaternionYaw(0, 0, q[0], q[1]) - yaw) <= 2.3e-16);
	}
	CHECK(off == 0);
	CHECK(worstNorm < 1e-9);
}

TEST_CASE("csv::exact and csv::exactTime: numbers and timestamps read back unchanged", "[io]")
{
	for (const double v : {0.1, 1.0 / 3, 53.26805123456789, -0.52445, 1e-300, 6.277384e5})
		CHECK(std::strtod(spf::csv::exact(v).c_str(), nullptr) == v);
	CHECK(spf::csv::exact(0.35) == "0.35");
	for (int k = 0; k < 5000; ++k)
	{
		const auto t = mrpt::Clock::fromDouble(1.0e9 + k / 3.4);
		const std::string s = spf::csv::exactTime(t);
		CHECK(mrpt::Clock::fromDouble(std::strtod(s.c_str(), nullptr)) == t);
	}
	CHECK(spf::csv::exactTime(mrpt::Clock::fromDouble(1.0e9 + 0.5)) == "1000000000.5000000");
}
