#include "MapInput.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "libspf/core/Error.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SurveyMapBuilder.h"

namespace spf::cli
{
namespace
{
bool looksLikeSurvey(const std::string& path)
{
	std::string ext = std::filesystem::path(path).extension().string();
	std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
	return ext == ".geojson" || ext == ".json" || ext == ".gpkg" || ext == ".shp" || ext == ".csv" || ext == ".kml";
}
}  // namespace

MapGeometry loadMapInput(const std::string& path, const std::string& surveyConfig)
{
	if (!looksLikeSurvey(path)) return CSemanticWallMap::loadFromFile(path)->geometry();
	const SurveyConfig cfg = surveyConfig.empty() ? SurveyConfig{} : loadSurveyConfig(surveyConfig);
	return buildMapFromSurvey(path, cfg);
}

GeoOrigin parseOrigin(const std::string& text)
{
	std::vector<double> v;
	std::stringstream ss(text);
	std::string item;
	while (std::getline(ss, item, ','))
	{
		char* end = nullptr;
		const double d = std::strtod(item.c_str(), &end);
		if (item.empty() || *end != '\0' || !std::isfinite(d))
			throw Error("--origin '" + text + "': '" + item + "' is not a number (expected lat,lon[,height])");
		v.push_back(d);
	}
	if (v.size() != 2 && v.size() != 3) throw Error("--origin '" + text + "': expected lat,lon[,height]");
	return GeoOrigin(v[0], v[1], v.size() == 3 ? v[2] : 0.0);  // throws for latitude/longitude out of range
}

std::optional<GeoOrigin> originFrom(const std::string& originText, const std::string& mapPath, const std::string& surveyConfig)
{
	if (!originText.empty()) return parseOrigin(originText);
	if (!mapPath.empty()) return loadMapInput(mapPath, surveyConfig).origin;
	return std::nullopt;
}
}  // namespace spf::cli
