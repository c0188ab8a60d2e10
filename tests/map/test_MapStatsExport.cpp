#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "libspf/geo/SurveyReader.h"
#include "libspf/map/MapExport.h"
#include "libspf/map/MapStats.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/TempPath.h"

using namespace spf;

namespace
{
const std::string kRiseholme = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
const std::string kRowLines = std::string(SPF_SOURCE_DIR) + "/tests/map/data/rowlines.geojson";
const auto T = classIndex(LandmarkClass::Trunk);
const auto P = classIndex(LandmarkClass::Pole);
}  // namespace

TEST_CASE("MapStats: Riseholme counts and lengths", "[map][stats]")
{
	const MapGeometry g = buildMapFromSurvey(kRiseholme, SurveyConfig{});
	const MapStats s = computeMapStats(g);
	CHECK(s.rows.size() == 10);
	CHECK(s.landmarks[T] == 120);
	CHECK(s.landmarks[P] == 40);
	CHECK(s.walls[T] == 90);
	CHECK(s.walls[P] == 60);
	double sum = 0;
	for (const auto& w : g.walls) sum += std::hypot(w.x1 - w.x0, w.y1 - w.y0);
	CHECK(s.totalWallLength == Approx(sum).epsilon(1e-12));
	CHECK(s.wallLength[T] + s.wallLength[P] == Approx(sum).epsilon(1e-12));
	for (const auto& r : s.rows)
	{
		CHECK(r.landmarks == 16);
		CHECK(r.walls == 15);
		CHECK(r.wallLength == Approx(16.9).margin(0.3));
	}
	CHECK(s.maxLat > s.minLat);
	CHECK(s.minLat == Approx(53.268).margin(0.001));
	const auto json = nlohmann::json::parse(formatMapStatsJson(s));
	CHECK(json["walls"]["trunk"] == 90);
	CHECK(json["walls"]["pole"] == 60);
	CHECK(json["landmarks"]["pole"] == 40);
	CHECK(json["rows"] == 10);
	CHECK(json["row_list"][9]["name"] == "row_10");
	CHECK(json["row_list"][9]["walls"] == 15);
	CHECK(json["total_wall_length_m"].get<double>() == Approx(sum).epsilon(1e-12));
	CHECK(json["origin"]["lat"].get<double>() == g.origin.latDeg());
	CHECK(formatMapStats(s).find("walls: 150 (trunk 90, pole 60)") != std::string::npos);
}

TEST_CASE("MapStats: row-line fixture lengths by hand", "[map][stats]")
{
	const MapStats s = computeMapStats(buildMapFromSurvey(kRowLines, SurveyConfig{}));
	// 8 rows of 26 m, 2 of 14 m; pole walls per 6 m span 2 x 0.9 m, end segments 1 m.
	CHECK(s.totalWallLength == Approx(8 * 26 + 2 * 14).margin(1e-3));
	CHECK(s.wallLength[P] == Approx(8 * (2 + 4 * 1.8) + 2 * (2 + 2 * 1.8)).margin(1e-3));
	CHECK(s.wallLength[T] == Approx(8 * 4 * 4.2 + 2 * 2 * 4.2).margin(1e-3));
}

TEST_CASE("MapExport: the GeoJSON reads back with GDAL as the map's walls and landmarks", "[map][export]")
{
	const MapGeometry g = buildMapFromSurvey(kRiseholme, SurveyConfig{});
	const std::string path = spf::test::scratchPath("test_map_export.geojson");
	exportMapGeoJson(g, path, {true});
	SurveyReadOptions opt;
	opt.nameAttribute = "id";
	const Survey back = readSurvey(path, opt);
	REQUIRE(back.features.size() == g.walls.size() + g.landmarks.size());
	CHECK(back.sourceCrs == "WGS 84");
	std::size_t walls = 0, landmarks = 0;
	for (const auto& f : back.features)
	{
		const std::string kind = *f.attribute("kind");
		const int row = std::stoi(*f.attribute("row_index"));
		if (kind == "wall")
		{
			const Wall& w = g.walls.at(std::stoul(*f.attribute("wall_index")));
			REQUIRE(f.kind == SurveyFeature::Kind::Lines);
			CHECK(*f.attribute("class") == className(w.cls));
			CHECK(*f.attribute("row") == g.rowNames.at(w.row));
			CHECK(row == w.row);
			const auto a = g.origin.toLocal({f.parts[0][0].lat_deg, f.parts[0][0].lon_deg, g.origin.heightM()});
			const auto b = g.origin.toLocal({f.parts[0][1].lat_deg, f.parts[0][1].lon_deg, g.origin.heightM()});
			CHECK(a.x == Approx(w.x0).margin(1e-6));
			CHECK(a.y == Approx(w.y0).margin(1e-6));
			CHECK(b.x == Approx(w.x1).margin(1e-6));
			CHECK(b.y == Approx(w.y1).margin(1e-6));
			CHECK(std::stod(*f.attribute("length_m")) == Approx(std::hypot(w.x1 - w.x0, w.y1 - w.y0)).margin(1e-9));
			++walls;
		}
		else
		{
			CHECK(kind == "landmark");
			CHECK_FALSE(f.attribute("wall_index"));	 // null for landmarks
			const Landmark& l = g.landmarks.at(landmarks);
			CHECK(f.name == l.id);
			CHECK(*f.attribute("class") == className(l.cls));
			const auto p = g.origin.toLocal({f.parts[0][0].lat_deg, f.parts[0][0].lon_deg, g.origin.heightM()});
			CHECK(p.x == Approx(l.x).margin(1e-6));
			++landmarks;
		}
	}
	CHECK(walls == 150);
	CHECK(landmarks == 160);

	// Without landmarks: walls only.
	exportMapGeoJson(g, path);
	CHECK(readSurvey(path, opt).features.size() == 150);
}
