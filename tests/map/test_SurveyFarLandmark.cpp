// A surveyed landmark kilometres from its row, on the row's own line (a typo in its
// coordinates): the distance to the line is small, the gap to its neighbours is not.

#include <catch2/catch.hpp>

#include "libspf/geo/SurveyReader.h"
#include "libspf/map/SurveyConfig.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/Errors.h"

using namespace spf;
using spf::test::contains;
using spf::test::errorOf;

TEST_CASE("SurveyMapBuilder: a landmark 1 km or 30 km along its row is reported", "[map][survey][errors]")
{
	const std::string riseholme = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
	const Survey base = readSurvey(riseholme);
	auto find = [](Survey& s, const std::string& name) -> GeodeticPoint& {
		for (auto& f : s.features)
			if (f.name == name) return f.parts[0][0];
		FAIL("no feature " << name);
		return s.features.front().parts[0][0];
	};
	for (const double km : {1.0, 30.0})
	{
		CAPTURE(km);
		Survey s = base;
		const GeodeticPoint first = find(s, "ROW03VINE01");
		GeodeticPoint& last = find(s, "ROW03VINE12");
		// Row 3 is ~15.4 m long: move its last vine `km` further along the row's own direction.
		const double k = km * 1000.0 / 15.4;
		last.lat_deg += k * (last.lat_deg - first.lat_deg);
		last.lon_deg += k * (last.lon_deg - first.lon_deg);
		const std::string e = errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); });
		CHECK(contains(e, "(ROW03VINE12) is "));
		CHECK(contains(e, "from its nearest neighbour along row 'row_3' (threshold 50.000 m)"));
		SurveyConfig warn;
		warn.offRow.policy = CheckPolicy::Warn;
		BuildReport report;
		buildMapFromSurvey(s, warn, &report);
		CHECK_FALSE(report.warnings.empty());
	}
	CHECK(errorOf([&] { buildMapFromSurvey(base, SurveyConfig{}); }).empty());
}
