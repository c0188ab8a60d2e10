#include "libspf/sim/SurveySite.h"

#include "libspf/map/SurveyConfig.h"
#include "libspf/map/SurveyMapBuilder.h"

namespace spf::sim
{
Site siteFromSurvey(const std::string& surveyPath, const std::string& configPath)
{
	const SurveyConfig cfg = configPath.empty() ? SurveyConfig{} : loadSurveyConfig(configPath);
	return siteFromGeometry(buildMapFromSurvey(surveyPath, cfg));
}

GeoOrigin defaultMapOrigin(const std::string& surveyPath) { return buildMapFromSurvey(surveyPath, SurveyConfig{}).origin; }
}  // namespace spf::sim
