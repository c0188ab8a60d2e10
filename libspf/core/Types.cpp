#include "libspf/core/Types.h"

#include <algorithm>
#include <cctype>

namespace spf
{
std::string_view className(LandmarkClass c)
{
	switch (c)
	{
		case LandmarkClass::Background: return "background";
		case LandmarkClass::Trunk: return "trunk";
		case LandmarkClass::Pole: return "pole";
	}
	return "unknown";
}

std::optional<LandmarkClass> parseClassName(std::string_view name)
{
	std::string s(name);
	std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
	if (s == "background") return LandmarkClass::Background;
	if (s == "trunk") return LandmarkClass::Trunk;
	if (s == "pole" || s == "post") return LandmarkClass::Pole;
	return std::nullopt;
}
}  // namespace spf
