#include "libspf/io/CsvText.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "libspf/core/Error.h"

namespace spf::csv
{
void stripCr(std::string& line)
{
	if (!line.empty() && line.back() == '\r') line.pop_back();
}

void split(const std::string& line, std::vector<std::string>& out)
{
	out.clear();
	std::size_t start = 0;
	while (true)
	{
		const auto comma = line.find(',', start);
		if (comma == std::string::npos)
		{
			out.emplace_back(line, start);
			return;
		}
		out.emplace_back(line, start, comma - start);
		start = comma + 1;
	}
}

void splitViews(std::string_view line, std::vector<std::string_view>& out)
{
	out.clear();
	std::size_t start = 0;
	while (true)
	{
		const auto comma = line.find(',', start);
		if (comma == std::string_view::npos)
		{
			out.push_back(line.substr(start));
			return;
		}
		out.push_back(line.substr(start, comma - start));
		start = comma + 1;
	}
}

std::string_view trimView(std::string_view s)
{
	const auto b = s.find_first_not_of(" \t");
	if (b == std::string_view::npos) return {};
	const auto e = s.find_last_not_of(" \t");
	return s.substr(b, e - b + 1);
}

std::string trim(const std::string& s)
{
	const auto b = s.find_first_not_of(" \t");
	if (b == std::string::npos) return {};
	const auto e = s.find_last_not_of(" \t");
	return s.substr(b, e - b + 1);
}

double parseDouble(std::string_view field, const std::function<std::string()>& context)
{
	const std::string_view t = trimView(field);
	double v = 0;
	const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
	if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
	{
		// from_chars rejects a leading '+' and out-of-range values that strtod accepts.
		return parseDouble(std::string(field), context());
	}
	if (!std::isfinite(v)) throw NonFiniteError(context() + ": non-finite value '" + std::string(t) + "'");
	return v;
}

double parseDouble(const std::string& field, const std::string& context)
{
	const std::string t = trim(field);
	char* end = nullptr;
	const double v = std::strtod(t.c_str(), &end);
	if (t.empty() || end == t.c_str() || *end != '\0')
		throw Error(context + ": not a number: '" + t + "'");
	// strtod also reads C's hexadecimal numbers ("0x10"): no dataset file writes them.
	if (t.find_first_of("xX") != std::string::npos && std::isfinite(v))
		throw Error(context + ": not a decimal number: '" + t + "'");
	if (!std::isfinite(v)) throw NonFiniteError(context + ": non-finite value '" + t + "'");
	return v;
}

std::string exact(double v)
{
	char buf[32];
	for (int digits = 15; digits <= 17; ++digits)
	{
		std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
		if (std::strtod(buf, nullptr) == v) break;
	}
	return buf;
}

std::string exactTime(mrpt::Clock::time_point t)
{
	// MRPT counts 100 ns ticks since 1601-01-01 (FILETIME); 1970 is this many ticks later.
	constexpr long long kUnixEpochTicks = 116444736000000000LL;
	const long long ticks = static_cast<long long>(t.time_since_epoch().count()) - kUnixEpochTicks;
	if (ticks < 0) return exact(mrpt::Clock::toDouble(t));
	char buf[48];
	std::snprintf(buf, sizeof(buf), "%lld.%07lld", ticks / 10000000LL, ticks % 10000000LL);
	return buf;
}
}  // namespace spf::csv
