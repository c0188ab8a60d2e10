#pragma once
// Synthetic 2D scans of known circles (trunks, posts) and clutter segments, with Gaussian
// range noise: ground truth for testing and timing the LiDAR front-end.

#include <cstdint>
#include <vector>

#include "libspf/frontend/PlanarScan.h"
#include "libspf/core/Types.h"

namespace spf::frontend
{
struct SyntheticCircle
{
	double x = 0, y = 0, r = 0.04;	//!< sensor frame [m]
	LandmarkClass cls = LandmarkClass::Trunk;
};
struct SyntheticSegment
{
	double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct SyntheticScanSpec
{
	std::vector<SyntheticCircle> circles;
	std::vector<SyntheticSegment> segments;	 //!< walls, hedges, boxes: not landmarks
	int beams = 1083;  //!< over the full circle
	double rangeNoise = 0.01;  //!< 1-sigma [m]
	double maxRange = 30;
	double dropout = 0;	 //!< probability that a return is missing
	std::uint64_t seed = 1;
};

/** Ray-casts the scene (nearest hit per beam). Deterministic for a seed. `hitCircle`, if
 * given, receives per beam the index of the circle hit (-1: none / a segment / dropped). */
PlanarScan renderSyntheticScan(const SyntheticScanSpec& spec, std::vector<int>* hitCircle = nullptr);

/** A vineyard-like scene around the sensor: two rows at +-rowHalfWidth, trunks every
 * `spacing` m with a post every `postEvery` trunks, random radii in the published ranges
 * (trunks 1.5-5 cm, posts 3.75-6.25 cm), plus `clutter` random long segments. */
SyntheticScanSpec vineyardScene(std::uint64_t seed, double rowHalfWidth = 1.25, double spacing = 1.4,
	int postEvery = 4, int clutter = 2);

}  // namespace spf::frontend
