#pragma once
// The vineyard site the simulator drives through: its georeference, the row-aligned frame
// and the true positions of every planted vine and post. Made either from a parametric layout
// (rows, spacings, bearing, curvature) or from a surveyed map.

#include <string>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/geo/GeoOrigin.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf::sim
{
/** Parameters of a regular vineyard block. */
struct LayoutParams
{
	int rows = 10;
	double rowLength = 16.9;  //!< first to last post of a row [m]
	double rowSpacing = 2.5;  //!< between row lines [m]
	double vineSpacing = 1.127;	 //!< pitch between consecutive plants/posts along a row [m]
	int postEvery = 4;	//!< a post, `postEvery` vines, a post, ... and a post at the row end
	double rowBearingDeg = 0;  //!< compass bearing of the rows (clockwise from north) [deg]
	double curvature = 0;  //!< bow of the rows: lateral offset curvature * s^2 / 2 [1/m]
	/** Geodetic position of the block's centre: the origin of the simulator's local frame. */
	GeodeticPoint origin{53.268, -0.5245, 0.0};
};

/** Reads a layout YAML (keys rows, row_length, row_spacing, vine_spacing, post_every,
 * row_bearing_deg, curvature, origin: {lat, lon, height}). Unknown keys are errors. */
LayoutParams loadLayoutParams(const std::string& yamlPath);

/** True for a layout YAML (.yaml / .yml); a scenario's `layout:` may instead name a survey
 * (GeoJSON, GeoPackage, ...), whose landmarks are then the world. */
bool isLayoutFile(const std::string& path);

/** Row-aligned coordinates (s along the rows, l across them) mapped to the local ENU frame:
 *   p(s, l) = o + s u + (l + curvature s^2 / 2) n
 * so rows and corridors are the curves l = const (parallel bows for a small curvature). */
struct RowFrame
{
	double ox = 0, oy = 0;	//!< local position of s = l = 0
	double ux = 0, uy = 1;	//!< along the rows
	double nx = 1, ny = 0;	//!< across the rows, towards increasing row index
	double curvature = 0;

	void toLocal(double s, double l, double& x, double& y) const;
	/** Heading (ENU yaw, rad) of a motion with row-frame direction (ds, dl) at (s, l). */
	double heading(double s, double l, double ds, double dl) const;
	/** Row-frame coordinates of a local point (exact inverse of toLocal). */
	void toRowFrame(double x, double y, double& s, double& l) const;
};

/** One row line: l = const between sBegin and sEnd. */
struct RowLine
{
	std::string name;  //!< "row_1", ... (the survey's row ids)
	double l = 0;
	double sBegin = 0, sEnd = 0;
};

/** A planted vine or post at its true position. */
struct PlantedLandmark
{
	double x = 0, y = 0;  //!< local ENU [m]
	LandmarkClass cls = LandmarkClass::Trunk;
	int row = 0;  //!< index into Site::rows
	int numberInRow = 0;  //!< 1-based count of its class within the row (names)
	std::string name;  //!< the survey feature name (ROW01VINE01, row_1_post_0, ...)
};

struct Site
{
	GeoOrigin origin;  //!< the simulator's local ENU frame
	RowFrame frame;
	std::vector<RowLine> rows;	//!< ordered by l
	std::vector<PlantedLandmark> landmarks;
};

/** The regular block of `p`, centred so that the local origin is the centroid of its
 * landmarks (a default map built from its survey then shares the frame). */
Site siteFromLayout(const LayoutParams& p);

/** The site of a surveyed map: landmarks as surveyed (the survey is the truth), the row
 * frame fitted to the rows' common direction, row lines at each row's mean offset. */
Site siteFromGeometry(const MapGeometry& map);
}  // namespace spf::sim
