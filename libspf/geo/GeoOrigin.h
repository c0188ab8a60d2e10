#pragma once
// The georeference of a map: the origin of its local east-north-up tangent plane.
// Every map stores one, and GPS fixes are converted with the map's own origin, so that
// the map and the fixes can never be in different frames.

#include <mrpt/math/TPoint3D.h>
#include <mrpt/topography/data_types.h>

namespace spf
{
struct GeodeticPoint
{
	double lat_deg = 0, lon_deg = 0, height_m = 0;
};

class GeoOrigin
{
   public:
	GeoOrigin() = default;
	GeoOrigin(double lat_deg, double lon_deg, double height_m = 0);

	/** WGS84 geodetic -> local ENU [m]. */
	mrpt::math::TPoint3D toLocal(const GeodeticPoint& p) const;
	/** Local ENU [m] -> WGS84 geodetic (exact inverse of toLocal, to < 1e-6 m). */
	GeodeticPoint toGeodetic(const mrpt::math::TPoint3D& enu) const;

	double latDeg() const { return m_origin.lat; }
	double lonDeg() const { return m_origin.lon; }
	double heightM() const { return m_origin.height; }
	const mrpt::topography::TGeodeticCoords& coords() const { return m_origin; }

	bool operator==(const GeoOrigin& o) const
	{
		return m_origin.lat.decimal_value == o.m_origin.lat.decimal_value &&
			   m_origin.lon.decimal_value == o.m_origin.lon.decimal_value &&
			   m_origin.height == o.m_origin.height;
	}

   private:
	mrpt::topography::TGeodeticCoords m_origin;
};
}  // namespace spf
