#include "libspf/geo/GeoOrigin.h"

#include <array>
#include <cmath>

#include "libspf/core/Error.h"

// WGS84 conversions written out here rather than taken from mrpt::topography: MRPT 2.5's
// ENU->geocentric->geodetic path is not an exact inverse of geodeticToENU_WGS84 (errors of
// centimetres to metres at a few hundred metres from the origin), and the map export and
// the GPS fixes must agree to well below a millimetre.

namespace spf
{
namespace
{
constexpr double kA = 6378137.0;  // WGS84 semi-major axis [m]
constexpr double kF = 1.0 / 298.257223563;
constexpr double kE2 = kF * (2.0 - kF);	 // first eccentricity squared
constexpr double kDeg = M_PI / 180.0;

using Vec3 = std::array<double, 3>;

Vec3 geodeticToEcef(double lat_deg, double lon_deg, double h)
{
	const double lat = lat_deg * kDeg, lon = lon_deg * kDeg;
	const double s = std::sin(lat), c = std::cos(lat);
	const double n = kA / std::sqrt(1.0 - kE2 * s * s);
	return {(n + h) * c * std::cos(lon), (n + h) * c * std::sin(lon), (n * (1.0 - kE2) + h) * s};
}

// Iterative inverse; converges to < 1e-12 rad in a handful of iterations anywhere on Earth
// away from the geocentre.
GeodeticPoint ecefToGeodetic(const Vec3& p)
{
	const double lon = std::atan2(p[1], p[0]);
	const double r = std::hypot(p[0], p[1]);
	double lat = std::atan2(p[2], r * (1.0 - kE2));
	double h = 0;
	for (int i = 0; i < 20; ++i)
	{
		const double s = std::sin(lat);
		const double n = kA / std::sqrt(1.0 - kE2 * s * s);
		h = (std::abs(std::cos(lat)) > 1e-9) ? r / std::cos(lat) - n : std::abs(p[2]) - n * (1.0 - kE2);
		const double next = std::atan2(p[2], r * (1.0 - kE2 * n / (n + h)));
		const bool converged = std::abs(next - lat) < 1e-14;
		lat = next;
		if (converged) break;
	}
	return {lat / kDeg, lon / kDeg, h};
}
}  // namespace

GeoOrigin::GeoOrigin(double lat_deg, double lon_deg, double height_m)
	: m_origin(lat_deg, lon_deg, height_m)
{
	if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg) || !std::isfinite(height_m) ||
		std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 180.0)
		throw Error(
			"invalid georeference origin (lat " + std::to_string(lat_deg) + ", lon " +
			std::to_string(lon_deg) + ", height " + std::to_string(height_m) + ")");
}

mrpt::math::TPoint3D GeoOrigin::toLocal(const GeodeticPoint& p) const
{
	const Vec3 o = geodeticToEcef(latDeg(), lonDeg(), heightM());
	const Vec3 q = geodeticToEcef(p.lat_deg, p.lon_deg, p.height_m);
	const double dx = q[0] - o[0], dy = q[1] - o[1], dz = q[2] - o[2];
	const double lat = latDeg() * kDeg, lon = lonDeg() * kDeg;
	const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
	return {
		-so * dx + co * dy,	 //
		-sl * co * dx - sl * so * dy + cl * dz,
		cl * co * dx + cl * so * dy + sl * dz};
}

GeodeticPoint GeoOrigin::toGeodetic(const mrpt::math::TPoint3D& enu) const
{
	const Vec3 o = geodeticToEcef(latDeg(), lonDeg(), heightM());
	const double lat = latDeg() * kDeg, lon = lonDeg() * kDeg;
	const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
	const double e = enu.x, n = enu.y, u = enu.z;
	const Vec3 q = {
		o[0] - so * e - sl * co * n + cl * co * u,	//
		o[1] + co * e - sl * so * n + cl * so * u,	//
		o[2] + cl * n + sl * u};
	return ecefToGeodetic(q);
}
}  // namespace spf
