#pragma once
// Test helper: sample autocorrelation of a zero-mean series (e.g. a GPS bias).

#include <cstddef>
#include <vector>

namespace spf::test
{
/** Sample autocorrelation of x at `lag`, x treated as zero-mean (noise models are). */
inline double autocorrelation(const std::vector<double>& x, std::size_t lag)
{
	double num = 0, den = 0;
	for (std::size_t i = 0; i < x.size(); ++i) den += x[i] * x[i];
	for (std::size_t i = 0; i + lag < x.size(); ++i) num += x[i] * x[i + lag];
	return (num / double(x.size() - lag)) / (den / double(x.size()));
}
}  // namespace spf::test
