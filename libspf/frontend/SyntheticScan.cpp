#include "libspf/frontend/SyntheticScan.h"

#include <cmath>
#include <limits>
#include <random>

namespace spf::frontend
{
PlanarScan renderSyntheticScan(const SyntheticScanSpec& spec, std::vector<int>* hitCircle)
{
	if (hitCircle) hitCircle->clear();
	std::mt19937_64 rng(spec.seed);
	std::normal_distribution<double> noise(0.0, spec.rangeNoise);
	std::uniform_real_distribution<double> u01(0.0, 1.0);
	PlanarScan s;
	s.maxRange = float(spec.maxRange);
	s.wrapsAround = true;
	const double step = 2 * M_PI / spec.beams;
	for (int i = 0; i < spec.beams; ++i)
	{
		const double a = -M_PI + (i + 0.5) * step;
		const double dx = std::cos(a), dy = std::sin(a);
		double best = std::numeric_limits<double>::infinity();
		int bestCircle = -1;
		for (std::size_t ci = 0; ci < spec.circles.size(); ++ci)
		{
			const auto& c = spec.circles[ci];
			// |t d - c|^2 = r^2
			const double b = dx * c.x + dy * c.y;
			const double disc = b * b - (c.x * c.x + c.y * c.y - c.r * c.r);
			if (disc < 0) continue;
			const double t = b - std::sqrt(disc);
			if (t > 0 && t < best) best = t, bestCircle = int(ci);
		}
		for (const auto& g : spec.segments)
		{
			const double ex = g.x1 - g.x0, ey = g.y1 - g.y0;
			const double den = dx * ey - dy * ex;
			if (std::abs(den) < 1e-12) continue;
			const double t = (g.x0 * ey - g.y0 * ex) / den;
			const double v = (g.x0 * dy - g.y0 * dx) / den;
			if (t > 0 && v >= 0 && v <= 1 && t < best) best = t, bestCircle = -1;
		}
		const double n = noise(rng);
		const bool drop = u01(rng) < spec.dropout;
		s.angles.push_back(float(a));
		const bool hit = std::isfinite(best) && best <= spec.maxRange && !drop;
		s.ranges.push_back(hit ? float(best + n) : float(spec.maxRange + 1));
		s.valid.push_back(hit);
		if (hitCircle) hitCircle->push_back(hit ? bestCircle : -1);
	}
	return s;
}

SyntheticScanSpec vineyardScene(std::uint64_t seed, double half, double spacing, int postEvery, int clutter)
{
	std::mt19937_64 rng(seed);
	std::uniform_real_distribution<double> u01(0.0, 1.0);
	SyntheticScanSpec spec;
	spec.seed = seed * 7919 + 1;
	const double offset = u01(rng) * spacing;  // robot position along the row
	for (int side : {-1, 1})
		for (int k = -5; k <= 5; ++k)
		{
			SyntheticCircle c;
			c.x = k * spacing - offset + 0.05 * (u01(rng) - 0.5);
			c.y = side * half + 0.05 * (u01(rng) - 0.5);
			const bool post = ((k % postEvery) + postEvery) % postEvery == 0;
			c.cls = post ? LandmarkClass::Pole : LandmarkClass::Trunk;
			c.r = post ? 0.0375 + 0.025 * u01(rng) : 0.015 + 0.035 * u01(rng);
			spec.circles.push_back(c);
		}
	for (int k = 0; k < clutter; ++k)
	{
		// Long things (a hedge, a parked trailer side) outside the corridor.
		const double a = u01(rng) * 2 * M_PI, d = 2.5 + 1.5 * u01(rng), len = 0.6 + 1.0 * u01(rng);
		const double cx = d * std::cos(a), cy = d * std::sin(a), o = a + M_PI / 2;
		spec.segments.push_back({cx - 0.5 * len * std::cos(o), cy - 0.5 * len * std::sin(o),
			cx + 0.5 * len * std::cos(o), cy + 0.5 * len * std::sin(o)});
	}
	return spec;
}
}  // namespace spf::frontend
