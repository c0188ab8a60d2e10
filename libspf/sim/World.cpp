#include "libspf/sim/World.h"

#include <algorithm>
#include <cmath>

#include "libspf/core/Error.h"

namespace spf::sim
{
namespace
{
double uniform(std::mt19937_64& rng, double lo, double hi)
{
	return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}

// Row-frame bounds of the block.
struct Bounds
{
	double s0, s1, l0, l1;
};

Bounds blockBounds(const Site& site)
{
	Bounds b{1e300, -1e300, 1e300, -1e300};
	for (const auto& r : site.rows)
	{
		b.s0 = std::min(b.s0, r.sBegin), b.s1 = std::max(b.s1, r.sEnd);
		b.l0 = std::min(b.l0, r.l), b.l1 = std::max(b.l1, r.l);
	}
	return b;
}

/** The landmarks as posts and trunks of random sizes; a trunk is missing with probability
 * missingVines (its flag in landmarkPresent cleared). */
void plantLandmarks(const Site& site, const WorldParams& p, std::mt19937_64& rng, World& w)
{
	w.landmarkPresent.assign(site.landmarks.size(), true);
	for (std::size_t i = 0; i < site.landmarks.size(); ++i)
	{
		const auto& lm = site.landmarks[i];
		Cylinder c;
		c.x = lm.x;
		c.y = lm.y;
		c.landmark = static_cast<int>(i);
		const double roll = uniform(rng, 0, 1);  // drawn for every landmark: stable streams
		if (lm.cls == LandmarkClass::Pole)
		{
			c.kind = CylinderKind::Pole;
			c.r = 0.5 * uniform(rng, p.postDiameterMin, p.postDiameterMax);
			c.z1 = uniform(rng, p.postHeightMin, p.postHeightMax);
		}
		else
		{
			c.kind = CylinderKind::Trunk;
			c.r = 0.5 * uniform(rng, p.trunkDiameterMin, p.trunkDiameterMax);
			c.z1 = uniform(rng, p.trunkHeightMin, p.trunkHeightMax);
			if (roll < p.missingVines)
			{
				w.landmarkPresent[i] = false;
				continue;
			}
		}
		w.cylinders.push_back(c);
	}
}

/** Where clutter may stand: off the driven path and clear of the landmark cylinders (the
 * first `landmarks` of the world's). */
struct Placement
{
	const World& w;
	std::size_t landmarks;
	const std::function<bool(double, double, double)>& nearPath;

	bool clearOfLandmarks(double x, double y, double r) const
	{
		for (std::size_t i = 0; i < landmarks; ++i)
		{
			const auto& c = w.cylinders[i];
			if (std::hypot(x - c.x, y - c.y) < c.r + r + 0.01) return false;
		}
		return true;
	}
	bool operator()(double x, double y, double r) const
	{
		return !(nearPath && nearPath(x, y, r)) && clearOfLandmarks(x, y, r);
	}
};

/** Weeds and grass over the block and the headlands. */
void addWeeds(const Site& site, const WorldParams& p, const Bounds& b, double spacing, std::mt19937_64& rng,
	const Placement& placeable, World& w)
{
	const double s0 = b.s0 - p.headlandDepth, s1 = b.s1 + p.headlandDepth;
	const double l0 = b.l0 - spacing, l1 = b.l1 + spacing;
	const double area = (s1 - s0) * (l1 - l0);
	const int n = p.weedsPerM2 > 0 ? std::poisson_distribution<int>(p.weedsPerM2 * area)(rng) : 0;
	for (int k = 0; k < n; ++k)
	{
		const double s = uniform(rng, s0, s1), l = uniform(rng, l0, l1);
		Cylinder c;
		c.kind = CylinderKind::Weed;
		c.r = uniform(rng, p.weedRadiusMin, p.weedRadiusMax);
		c.z0 = 0;
		c.z1 = uniform(rng, p.weedHeightMin, p.weedHeightMax);
		site.frame.toLocal(s, l, c.x, c.y);
		if (placeable(c.x, c.y, c.r)) w.cylinders.push_back(c);
	}
}

/** Foliage band along each row. */
void addFoliage(const Site& site, const WorldParams& p, std::mt19937_64& rng, const Placement& placeable, World& w)
{
	for (const auto& row : site.rows)
	{
		const double len = row.sEnd - row.sBegin;
		const int n = p.foliagePerM > 0 ? std::poisson_distribution<int>(p.foliagePerM * len)(rng) : 0;
		for (int k = 0; k < n; ++k)
		{
			const double s = uniform(rng, row.sBegin, row.sEnd);
			const double l = row.l + uniform(rng, -p.foliageHalfWidth, p.foliageHalfWidth);
			Cylinder c;
			c.kind = CylinderKind::Foliage;
			c.r = uniform(rng, p.foliageRadiusMin, p.foliageRadiusMax);
			const double za = uniform(rng, p.foliageZMin, p.foliageZMax);
			const double zb = uniform(rng, p.foliageZMin, p.foliageZMax);
			c.z0 = std::min(za, zb);
			c.z1 = std::max(za, zb);
			if (c.z1 - c.z0 < 0.02) c.z1 = c.z0 + 0.02;
			site.frame.toLocal(s, l, c.x, c.y);
			if (placeable(c.x, c.y, c.r)) w.cylinders.push_back(c);
		}
	}
}

/** Unmapped objects in the headlands, beyond the turning area. */
void addHeadlandObjects(const Site& site, const WorldParams& p, const Bounds& b, double spacing, std::mt19937_64& rng,
	const Placement& placeable, World& w)
{
	for (int k = 0, tries = 0; k < p.headlandObjects && tries < 1000 * (p.headlandObjects + 1); ++tries)
	{
		const bool atEnd = uniform(rng, 0, 1) < 0.5;
		const double depth = uniform(rng, 0.3 * p.headlandDepth, p.headlandDepth);
		const double s = atEnd ? b.s1 + depth : b.s0 - depth;
		const double l = uniform(rng, b.l0 - spacing, b.l1 + spacing);
		Cylinder c;
		c.kind = CylinderKind::HeadlandObject;
		c.r = uniform(rng, p.headlandObjectRadiusMin, p.headlandObjectRadiusMax);
		c.z1 = uniform(rng, p.headlandObjectHeightMin, p.headlandObjectHeightMax);
		site.frame.toLocal(s, l, c.x, c.y);
		if (!placeable(c.x, c.y, c.r)) continue;
		w.cylinders.push_back(c);
		++k;
	}
}
}  // namespace

World buildWorld(
	const Site& site, const WorldParams& p, std::mt19937_64& rng, const std::function<bool(double, double, double)>& nearPath)
{
	if (p.missingVines < 0 || p.missingVines > 1) throw Error("world: missing_vines must be in [0, 1]");
	if (p.weedsPerM2 < 0 || p.foliagePerM < 0 || p.headlandObjects < 0)
		throw Error("world: clutter densities and counts must be non-negative");
	World w;
	w.site = site;
	plantLandmarks(site, p, rng, w);
	const Placement placeable{w, w.cylinders.size(), nearPath};
	const Bounds b = blockBounds(site);
	const double spacing = site.rows.size() > 1 ? (b.l1 - b.l0) / (site.rows.size() - 1) : 2.5;
	// One engine for all three, in this order: reordering them changes every seeded world.
	addWeeds(site, p, b, spacing, rng, placeable, w);
	addFoliage(site, p, rng, placeable, w);
	addHeadlandObjects(site, p, b, spacing, rng, placeable, w);
	return w;
}
}  // namespace spf::sim
