#include "libspf/eval/ErrorStatistics.h"

#include <algorithm>
#include <cmath>

#include "libspf/core/Error.h"

namespace spf::eval
{
ErrorStatistics computeStatistics(const std::vector<double>& errors)
{
	if (errors.empty()) throw Error("error statistics: no errors to summarise");
	ErrorStatistics s;
	const auto n = static_cast<double>(errors.size());
	s.count = errors.size();
	double sum = 0;
	for (double e : errors)
	{
		sum += e;
		s.sse += e * e;
	}
	s.mean = sum / n;
	s.rmse = std::sqrt(s.sse / n);
	double var = 0;
	for (double e : errors) var += (e - s.mean) * (e - s.mean);
	s.std = std::sqrt(var / n);
	std::vector<double> sorted(errors);
	std::sort(sorted.begin(), sorted.end());
	s.min = sorted.front();
	s.max = sorted.back();
	const std::size_t mid = sorted.size() / 2;
	s.median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
	return s;
}

double autocorrelation(const std::vector<double>& x, std::size_t lag)
{
	if (lag >= x.size()) return 0.0;
	double num = 0, den = 0;
	for (std::size_t i = 0; i < x.size(); ++i) den += x[i] * x[i];
	for (std::size_t i = 0; i + lag < x.size(); ++i) num += x[i] * x[i + lag];
	return den > 0 ? (num / double(x.size() - lag)) / (den / double(x.size())) : 0.0;
}
}  // namespace spf::eval
