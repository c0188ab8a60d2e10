#include "libspf/core/NumericRange.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
std::string number(double v)
{
	std::ostringstream s;
	s.precision(10);
	s << v;
	return s.str();
}

std::string trimmed(const std::string& t)
{
	const auto b = t.find_first_not_of(" \t\r\n");
	if (b == std::string::npos) return {};
	const auto e = t.find_last_not_of(" \t\r\n");
	return t.substr(b, e - b + 1);
}
}  // namespace

NumericRange NumericRange::finite()
{
	constexpr double big = std::numeric_limits<double>::max();
	return {-big, big, false, false};
}

NumericRange NumericRange::atLeast(double lo) { return {lo, std::numeric_limits<double>::max(), false, false}; }

NumericRange NumericRange::above(double lo) { return {lo, std::numeric_limits<double>::max(), true, false}; }

void OptionCheck::operator()(bool ok, const std::string& what) const
{
	if (!ok) throw Error(m_prefix + what);
}

bool NumericRange::contains(double v) const
{
	if (!std::isfinite(v)) return false;
	if (loOpen ? !(v > lo) : !(v >= lo)) return false;
	if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
	return true;
}

std::string NumericRange::text() const
{
	constexpr double big = std::numeric_limits<double>::max();
	if (lo == -big && hi == big) return "a finite number";
	return std::string(loOpen ? "(" : "[") + number(lo) + ", " + (hi == big ? "inf" : number(hi)) +
		   (hiOpen || hi == big ? ")" : "]");
}

void checkRange(double value, const NumericRange& range, const std::string& what)
{
	if (!std::isfinite(value)) throw Error(what + ": " + number(value) + " is not a finite number");
	if (!range.contains(value)) throw Error(what + ": " + number(value) + " is outside " + range.text());
}

bool isNonFiniteNumber(const std::string& text)
{
	std::string t = trimmed(text);
	// YAML's spellings: .nan .NaN .NAN .inf -.inf +.Inf ...
	std::string lower;
	for (char c : t) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
	for (const char* y : {".nan", ".inf", "+.inf", "-.inf"})
		if (lower == y) return true;
	if (t.empty()) return false;
	errno = 0;
	char* end = nullptr;
	const double v = std::strtod(t.c_str(), &end);
	if (end != t.c_str() + t.size()) return false;	// not a number at all
	return !std::isfinite(v);
}

bool parseDecimal(const std::string& text, double& value)
{
	const std::string t = trimmed(text);
	if (t.empty()) return false;
	for (char c : t)
		if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'))
			return false;
	char* end = nullptr;
	const double v = std::strtod(t.c_str(), &end);
	if (end != t.c_str() + t.size() || !std::isfinite(v)) return false;
	value = v;
	return true;
}
}  // namespace spf
