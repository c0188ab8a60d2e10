#pragma once
// Summary statistics of a list of errors, as evo reports them (std with divisor n).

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
}  // namespace spf::eval
