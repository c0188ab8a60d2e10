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
	std::string tok;
	while (std::getline(ss, tok, ','))
	{
		char* end = nullptr;
		const double d = std::strtod(tok.c_str(), &end);
		if (tok.empty() || *end != '\0' || !std::isfinite(d))
			throw Error("--origin: '" + text + "' is not lat,lon[,height] in degrees");
		v.push_back(d);
	}
	if (v.size() < 2 || v.size() > 3) throw Error("--origin: '" + text + "' is not lat,lon[,height] in degrees");
	if (std::abs(v[0]) > 90 || std::abs(v[1]) > 180) throw Error("--origin: latitude/longitude out of range in '" + text + "'");
	return GeoOrigin(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
}

std::optional<GeoOrigin> originFrom(const std::string& originText, const std::string& mapPath, const std::string& surveyConfig)
{
	if (!originText.empty()) return parseOrigin(originText);
	if (!mapPath.empty()) return loadMapInput(mapPath, surveyConfig).origin;
	return std::nullopt;
}
}  // namespace spf::cli
