#pragma once
// The simulated physical world: vertical cylinders for trunks and posts (the landmarks) and
// for everything a real vineyard adds that no survey holds: weeds and grass, a foliage band
// along the rows (its density is the season), and unmapped objects in the headlands.

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "libspf/sim/Site.h"

namespace spf::sim
{
enum class CylinderKind : std::uint8_t
{
	Trunk,
	Pole,
	Weed,
	Foliage,
	HeadlandObject
};

struct Cylinder
{
	double x = 0, y = 0, r = 0;	 //!< local ENU centre and radius [m]
	double z0 = 0, z1 = 1;	//!< vertical extent above the ground [m]
	CylinderKind kind = CylinderKind::Trunk;
	int landmark = -1;	//!< index into Site::landmarks for trunks and posts, else -1
};

struct WorldParams
{
	double trunkDiameterMin = 0.03, trunkDiameterMax = 0.10;
	double postDiameterMin = 0.075, postDiameterMax = 0.125;
	double trunkHeightMin = 0.7, trunkHeightMax = 1.0;
	double postHeightMin = 1.6, postHeightMax = 2.0;
	/** Fraction of the surveyed vines that are absent in the world (dead, removed). */
	double missingVines = 0;
	/** Weeds and grass tufts per m^2 over the block and headlands. */
	double weedsPerM2 = 0;
	double weedRadiusMin = 0.005, weedRadiusMax = 0.02;
	double weedHeightMin = 0.05, weedHeightMax = 0.5;
	/** Foliage scatterers per metre of row (0 in winter; tens in summer). */
	double foliagePerM = 0;
	double foliageHalfWidth = 0.3;	//!< scattered up to this far from the row line [m]
	double foliageRadiusMin = 0.005, foliageRadiusMax = 0.02;
	double foliageZMin = 0.15, foliageZMax = 1.6;  //!< band extent (covers a low LiDAR)
	/** Unmapped objects (boxes, bins, vehicles) in the headlands, outside the driven turns. */
	int headlandObjects = 0;
	double headlandObjectRadiusMin = 0.1, headlandObjectRadiusMax = 0.4;
	double headlandObjectHeightMin = 0.5, headlandObjectHeightMax = 2.0;
	/** Headland depth beyond the row ends covered by weeds and objects [m]. */
	double headlandDepth = 6.0;
	/** Keep weeds, foliage and objects this far from the driven path [m]. */
	double pathClearance = 0.35;
};

struct World
{
	Site site;
	std::vector<Cylinder> cylinders;
	std::vector<bool> landmarkPresent;	//!< per Site::landmarks: planted in the world
};

/** Builds the world. `nearPath(x, y, radius)` (optional) tells whether a cylinder of that
 * radius at (x, y) would come within the clearance of the driven path: no clutter is placed
 * there (the robot would run it over). */
World buildWorld(
	const Site& site, const WorldParams& params, std::mt19937_64& rng,
	const std::function<bool(double, double, double)>& nearPath = {});
}  // namespace spf::sim
