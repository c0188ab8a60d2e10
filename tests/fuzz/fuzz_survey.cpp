// Survey files read through GDAL (here GeoJSON, from an in-memory file) and built into a map.
#include <cpl_vsi.h>

#include "FuzzSupport.h"
#include "libspf/map/SurveyConfig.h"
#include "libspf/map/SurveyMapBuilder.h"

SPF_FUZZ_TARGET(survey)
{
	static const std::string path = "/vsimem/spf-fuzz-" + std::to_string(::getpid()) + ".geojson";
	VSILFILE* f = VSIFileFromMemBuffer(path.c_str(), const_cast<GByte*>(data), vsi_l_offset(size), FALSE);
	if (!f) return 0;
	VSIFCloseL(f);
	spf::fuzz::expectOnlySpfErrors([&] { spf::buildMapFromSurvey(path, spf::SurveyConfig{}); });
	VSIUnlink(path.c_str());
	return 0;
}
