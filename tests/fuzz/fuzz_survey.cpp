// Survey files read through GDAL (here GeoJSON, from a scratch file) and built into a map.
// The input is a file as a user gives it: readSurvey checks that the path exists before GDAL
// opens it, so a GDAL in-memory path (/vsimem/) would be refused before any parsing.
#include "FuzzSupport.h"
#include "libspf/map/SurveyConfig.h"
#include "libspf/map/SurveyMapBuilder.h"

SPF_FUZZ_TARGET(survey)
{
	const auto path = spf::fuzz::asFile(data, size, ".geojson");
	return spf::fuzz::expectOnlySpfErrors([&] { spf::buildMapFromSurvey(path, spf::SurveyConfig{}); });
}
