#pragma once
// Small helpers for the plain comma-separated files of dataset folders (no quoting: the
// layout never quotes, and a quote character is then just data that fails to parse).

#include <mrpt/core/Clock.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "libspf/core/Error.h"

namespace spf::csv
{
/** Removes a trailing '\r' (files written on Windows). */
void stripCr(std::string& line);
/** Splits on ',' into `out` (reused to avoid allocations); "a,,b" gives 3 fields. */
void split(const std::string& line, std::vector<std::string>& out);
/** The same without copying: views into `line` (valid while `line` lives). */
void splitViews(std::string_view line, std::vector<std::string_view>& out);
std::string trim(const std::string& s);
std::string_view trimView(std::string_view s);
/** A NaN or infinity where a finite number is required (a distinct type so that callers can
 * count such inputs separately from malformed ones). */
class NonFiniteError : public Error
{
   public:
	using Error::Error;
};

/** Parses a finite number; throws spf::Error "<context>: not a number ..." or
 * NonFiniteError "<context>: non-finite value ...". */
double parseDouble(const std::string& field, const std::string& context);
/** The same for hot loops: the context is only built when there is an error. */
double parseDouble(std::string_view field, const std::function<std::string()>& context);

/** A double as the shortest decimal that reads back as the same double ("%.17g" at most). */
std::string exact(double v);
/** A timestamp as decimal seconds since 1970 with 7 decimals: exactly its 100 ns tick, which
 * reads back (through a double and mrpt::Clock::fromDouble) as the same time point. */
std::string exactTime(mrpt::Clock::time_point t);
}  // namespace spf::csv
