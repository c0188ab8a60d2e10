#include <catch2/catch.hpp>

#include "libspf/core/Error.h"
#include "libspf/geo/GeoOrigin.h"

#include <mrpt/topography/conversions.h>

#include <cmath>

using spf::GeodeticPoint;
using spf::GeoOrigin;

TEST_CASE("GeoOrigin: local and geodetic conversions are inverse", "[geo]")
{
	const GeoOrigin origin(53.268, -0.5245, 60.0);
	for (const auto& enu : {mrpt::math::TPoint3D(0, 0, 0), mrpt::math::TPoint3D(120.5, -37.25, 1.5),
							mrpt::math::TPoint3D(-2000, 1500, -3)})
	{
		const GeodeticPoint g = origin.toGeodetic(enu);
		const auto back = origin.toLocal(g);
		CHECK(back.x == Approx(enu.x).margin(1e-6));
		CHECK(back.y == Approx(enu.y).margin(1e-6));
		CHECK(back.z == Approx(enu.z).margin(1e-6));
	}
}

TEST_CASE("GeoOrigin: one arc-second of latitude is about 30.9 m north", "[geo]")
{
	const GeoOrigin origin(53.268, -0.5245, 0.0);
	const auto p = origin.toLocal({53.268 + 1.0 / 3600.0, -0.5245, 0.0});
	CHECK(p.x == Approx(0.0).margin(1e-6));
	CHECK(p.y == Approx(30.92).margin(0.05));
}

TEST_CASE("GeoOrigin: invalid origins are rejected", "[geo]")
{
	CHECK_THROWS_AS(GeoOrigin(95.0, 0.0), spf::Error);
	CHECK_THROWS_AS(GeoOrigin(std::nan(""), 0.0), spf::Error);
}

TEST_CASE("GeoOrigin: agrees with MRPT's geodeticToENU_WGS84", "[geo]")
{
	const GeoOrigin origin(53.268, -0.5245, 60.0);
	const GeodeticPoint p{53.2695, -0.5201, 61.0};
	mrpt::math::TPoint3D ref;
	mrpt::topography::geodeticToENU_WGS84(
		mrpt::topography::TGeodeticCoords(p.lat_deg, p.lon_deg, p.height_m), ref, origin.coords());
	const auto ours = origin.toLocal(p);
	CHECK(ours.x == Approx(ref.x).margin(1e-6));
	CHECK(ours.y == Approx(ref.y).margin(1e-6));
	CHECK(ours.z == Approx(ref.z).margin(1e-6));
}
