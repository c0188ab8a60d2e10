#include "libspf/core/StrictConfigRead.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
std::string trimmed(std::string s)
{
	const auto notSpace = [](unsigned char c) { return !std::isspace(c); };
	s.erase(s.begin(), std::find_if(s.begin(), s.end(), notSpace));
	s.erase(std::find_if(s.rbegin(), s.rend(), notSpace).base(), s.end());
	return s;
}
std::string lower(std::string s)
{
	std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
	return s;
}
}  // namespace

double readNumber(
	const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key, double current)
{
	const std::string text = trimmed(source.read_string(section, key, "\x01"));
	if (text == "\x01") return current;
	const std::string l = lower(text);
	// YAML spellings of the special values
	if (l == ".nan" || l == "nan") return std::numeric_limits<double>::quiet_NaN();
	if (l == ".inf" || l == "inf" || l == "+.inf" || l == "+inf") return std::numeric_limits<double>::infinity();
	if (l == "-.inf" || l == "-inf") return -std::numeric_limits<double>::infinity();
	// Decimal only: strtod would also take hex ("0x10") and leading blanks.
	const bool decimal = !text.empty() && l.find("0x") == std::string::npos &&
		std::all_of(text.begin(), text.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'; });
	char* end = nullptr;
	const double v = decimal ? std::strtod(text.c_str(), &end) : 0.0;
	if (!decimal || end != text.c_str() + text.size()) throw Error(key + ": not a number: '" + text + "'");
	return v;
}

bool readBoolean(
	const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key, bool current)
{
	const std::string text = trimmed(source.read_string(section, key, "\x01"));
	if (text == "\x01") return current;
	const std::string l = lower(text);
	if (l == "true" || l == "yes" || l == "on" || l == "1") return true;
	if (l == "false" || l == "no" || l == "off" || l == "0") return false;
	throw Error(key + ": not a boolean: '" + text + "'");
}
}  // namespace spf
