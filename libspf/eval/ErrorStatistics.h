#pragma once
// Summary statistics of a list of errors, as evo reports them (std with divisor n), and the
// autocorrelation of an error series.

#include <cstddef>
#include <vector>

namespace spf::eval
{
struct ErrorStatistics
{
	std::size_t count = 0;
	double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0, sse = 0;
};

/** rmse = sqrt(mean(e^2)), population std, median of the sorted values (mean of the two middle
 * ones for an even count), sse = sum e^2. Throws spf::Error for an empty list. */
ErrorStatistics computeStatistics(const std::vector<double>& errors);

/** Sample autocorrelation of a series at `lag` (samples), the series taken as zero-mean (error
 * and noise series are): mean of x[i] x[i+lag] over the mean of x[i]^2. 0 for lag >= size or
 * an all-zero series. */
double autocorrelation(const std::vector<double>& x, std::size_t lag);
}  // namespace spf::eval
