#pragma once
// The importer's Gauss-Markov GPS noise without multipath outliers: what the hypothesis
// evidence is tested against.

#include "libspf/gps/GpsNoise.h"

namespace spf::test
{
inline GpsNoiseModel gaussMarkovNoiseWithoutOutliers(unsigned seed)
{
	GpsNoiseParams params;
	params.kind = GpsNoiseParams::Kind::GaussMarkov;
	params.outlierRate = 0;
	return GpsNoiseModel(params, seed);
}
}  // namespace spf::test
