#include <catch2/catch.hpp>

#include <mrpt/math/CQuaternion.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>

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
