#include <catch2/catch.hpp>

#include <ogr_spatialref.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>

#include "libspf/core/Error.h"
#include "tests/support/Errors.h"
#include "libspf/geo/SurveyReader.h"
#include "libspf/geo/VectorWriter.h"
#include "libspf/geometry/RowGeometry.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/TempPath.h"

using namespace spf;
using spf::test::contains;
using spf::test::errorOf;

namespace
{
const std::string kRiseholme = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
const std::string kRowLines = std::string(SPF_SOURCE_DIR) + "/tests/map/data/rowlines.geojson";

std::string tmp(const std::string& name) { return spf::test::scratchPath("test_map_") + name; }

std::map<LandmarkClass, int> countByClass(const std::vector<Landmark>& v)
{
	std::map<LandmarkClass, int> m;
	for (const auto& l : v) ++m[l.cls];
	return m;
}
std::map<LandmarkClass, int> countByClass(const std::vector<Wall>& v)
{
	std::map<LandmarkClass, int> m;
	for (const auto& w : v) ++m[w.cls];
	return m;
}

std::vector<const Landmark*> rowOf(const MapGeometry& g, int r)
{
	std::vector<const Landmark*> out;
	for (const auto& l : g.landmarks)
		if (l.row == r) out.push_back(&l);
	return out;
}

/** Walls must join exactly the consecutive landmarks of each row. */
void checkWallsJoinConsecutiveLandmarks(const MapGeometry& g)
{
	std::size_t w = 0;
	for (std::size_t i = 0; i + 1 < g.landmarks.size(); ++i)
	{
		const auto& a = g.landmarks[i];
		const auto& b = g.landmarks[i + 1];
		if (a.row != b.row) continue;
		REQUIRE(w < g.walls.size());
		const Wall& wall = g.walls[w++];
		CHECK(wall.x0 == a.x);
		CHECK(wall.y0 == a.y);
		CHECK(wall.x1 == b.x);
		CHECK(wall.y1 == b.y);
		CHECK(wall.row == a.row);
		const bool pole = a.cls == LandmarkClass::Pole || b.cls == LandmarkClass::Pole;
		CHECK(wall.cls == (pole ? LandmarkClass::Pole : LandmarkClass::Trunk));
	}
	CHECK(w == g.walls.size());
}

/** WGS84 -> EPSG:32630 (UTM 30N) for writing projected fixtures. */
class ToUtm30
{
   public:
	ToUtm30()
	{
		m_wgs.importFromEPSG(4326);
		m_utm.importFromEPSG(32630);
		m_wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
		m_utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
		m_ct.reset(OGRCreateCoordinateTransformation(&m_wgs, &m_utm));
		REQUIRE(m_ct);
	}
	std::pair<double, double> operator()(const GeodeticPoint& g) const
	{
		double x = g.lon_deg, y = g.lat_deg;
		REQUIRE(m_ct->Transform(1, &x, &y));
		return {x, y};
	}

   private:
	OGRSpatialReference m_wgs, m_utm;
	std::unique_ptr<OGRCoordinateTransformation> m_ct;
};

/** Rewrites a survey (all string attributes) in another format / CRS. */
void rewriteSurvey(const Survey& s, const std::string& path, const std::string& driver, const std::string& crs,
				   const std::vector<std::string>& fields, const std::vector<std::string>& layerOptions = {})
{
	ToUtm30 utm;
	VectorLayerSpec spec;
	spec.driver = driver;
	spec.crs = crs;
	spec.layerOptions = layerOptions;
	for (const auto& f : fields) spec.fields.push_back({f, VectorField::Type::String});
	std::vector<VectorFeatureOut> out;
	for (const auto& f : s.features)
	{
		VectorFeatureOut o;
		o.line = f.kind == SurveyFeature::Kind::Lines;
		for (const auto& p : f.parts.at(0)) o.xy.push_back(crs == "EPSG:32630" ? utm(p) : std::make_pair(p.lon_deg, p.lat_deg));
		for (const auto& k : fields) o.values.push_back(f.attribute(k).value_or(""));
		out.push_back(o);
	}
	writeVectorFile(path, spec, out);
}

const std::vector<std::string> kRiseholmeFields{"feature_name", "feature_type", "vine_vine_row_id", "row_post_id"};
}  // namespace

TEST_CASE("SurveyMapBuilder: Riseholme point survey", "[map][survey]")
{
	BuildReport report;
	const MapGeometry g = buildMapFromSurvey(kRiseholme, SurveyConfig{}, &report);
	CHECK(report.warnings.empty());
	CHECK(report.pointFeatures == 160);

	// Rows in natural order of their ids.
	std::vector<std::string> expectedRows;
	for (int k = 1; k <= 10; ++k) expectedRows.push_back("row_" + std::to_string(k));
	CHECK(g.rowNames == expectedRows);

	const auto lm = countByClass(g.landmarks);
	CHECK(g.landmarks.size() == 160);
	CHECK(lm.at(LandmarkClass::Trunk) == 120);
	CHECK(lm.at(LandmarkClass::Pole) == 40);
	const auto wc = countByClass(g.walls);
	CHECK(g.walls.size() == 150);
	CHECK(wc.at(LandmarkClass::Pole) == 60);
	CHECK(wc.at(LandmarkClass::Trunk) == 90);
	checkWallsJoinConsecutiveLandmarks(g);

	rows::P2 firstDir{0, 0};
	for (int r = 0; r < 10; ++r)
	{
		const auto row = rowOf(g, r);
		REQUIRE(row.size() == 16);
		// P tttt P tttt P tttt P, as surveyed
		std::string pattern;
		for (const auto* l : row) pattern += l->cls == LandmarkClass::Pole ? 'P' : 't';
		CHECK(pattern == "PttttPttttPttttP");
		// strictly monotonic along the row's own principal axis
		std::vector<rows::P2> pts;
		for (const auto* l : row) pts.push_back({l->x, l->y});
		const auto axis = rows::principalAxis(pts);
		const double sign = axis.along(pts.back()) > axis.along(pts.front()) ? 1 : -1;
		for (std::size_t i = 0; i + 1 < pts.size(); ++i) CHECK(sign * (axis.along(pts[i + 1]) - axis.along(pts[i])) > 0.5);
		// vines of a row in their surveyed order (ROWkkVINE01..12, one way or the other)
		std::vector<std::string> vines;
		for (const auto* l : row)
			if (l->cls == LandmarkClass::Trunk) vines.push_back(l->id);
		char first[32], last[32];
		std::snprintf(first, sizeof first, "ROW%02dVINE01", r + 1);
		std::snprintf(last, sizeof last, "ROW%02dVINE12", r + 1);
		CHECK(((vines.front() == first && vines.back() == last) || (vines.front() == last && vines.back() == first)));
		// every row runs the same way
		const rows::P2 dir{pts.back().x - pts.front().x, pts.back().y - pts.front().y};
		if (r == 0) firstDir = dir;
		CHECK(dir.x * firstDir.x + dir.y * firstDir.y > 0);
		const double len = std::hypot(dir.x, dir.y);
		CHECK(len == Approx(16.9).margin(0.3));
	}

	// Origin: the centroid of the surveyed points; their local centroid is then ~(0, 0).
	const Survey s = readSurvey(kRiseholme);
	double lat = 0, lon = 0;
	for (const auto& f : s.features)
	{
		lat += f.parts[0][0].lat_deg;
		lon += f.parts[0][0].lon_deg;
	}
	CHECK(g.origin.latDeg() == Approx(lat / 160).epsilon(1e-12));
	CHECK(g.origin.lonDeg() == Approx(lon / 160).epsilon(1e-12));
	double cx = 0, cy = 0;
	for (const auto& l : g.landmarks)
	{
		cx += l.x / 160;
		cy += l.y / 160;
	}
	CHECK(std::abs(cx) < 0.01);
	CHECK(std::abs(cy) < 0.01);
	// Each landmark converts back to its surveyed position (the map's frame is the origin's).
	for (const auto& l : g.landmarks)
		if (l.id == "ROW01VINE01")
		{
			const auto geo = g.origin.toGeodetic({l.x, l.y, 0});
			CHECK(geo.lat_deg == Approx(53.26818125).margin(1e-9));
			CHECK(geo.lon_deg == Approx(-0.52427621).margin(1e-9));
		}
}

TEST_CASE("SurveyMapBuilder: the same survey in UTM 30N (GeoJSON, GeoPackage) and as lon/lat CSV gives the same local map to a millimetre", "[map][survey]")
{
	const MapGeometry ref = buildMapFromSurvey(kRiseholme, SurveyConfig{});
	struct Variant
	{
		std::string driver, file, crs, crsName;
		std::vector<std::string> options;
	};
	for (const auto& v : std::vector<Variant>{
			 {"GeoJSON", "utm.geojson", "EPSG:32630", "WGS 84 / UTM zone 30N", {}},
			 {"GPKG", "utm.gpkg", "EPSG:32630", "WGS 84 / UTM zone 30N", {}},
			 {"CSV", "lonlat.csv", "", "WGS 84", {"GEOMETRY=AS_XY"}}})
	{
		INFO(v.driver);
		const std::string path = tmp(v.file);
		rewriteSurvey(readSurvey(kRiseholme), path, v.driver, v.crs, kRiseholmeFields, v.options);
		BuildReport report;
		const MapGeometry g = buildMapFromSurvey(path, SurveyConfig{}, &report);
		CHECK(report.sourceCrs == v.crsName);
		REQUIRE(g.landmarks.size() == ref.landmarks.size());
		CHECK(g.rowNames == ref.rowNames);
		CHECK(std::abs(g.origin.latDeg() - ref.origin.latDeg()) < 1e-9);
		double worst = 0;
		for (std::size_t i = 0; i < g.landmarks.size(); ++i)
		{
			CHECK(g.landmarks[i].id == ref.landmarks[i].id);
			worst = std::max(worst, std::hypot(g.landmarks[i].x - ref.landmarks[i].x, g.landmarks[i].y - ref.landmarks[i].y));
		}
		CHECK(worst < 1e-3);
		CHECK(g.walls.size() == ref.walls.size());
	}
}

TEST_CASE("SurveyMapBuilder: origin override", "[map][survey]")
{
	const MapGeometry ref = buildMapFromSurvey(kRiseholme, SurveyConfig{});
	SurveyConfig cfg;
	cfg.origin = GeodeticPoint{53.2675, -0.5250, 40.0};
	const MapGeometry g = buildMapFromSurvey(kRiseholme, cfg);
	CHECK(g.origin.latDeg() == 53.2675);
	CHECK(g.origin.lonDeg() == -0.5250);
	CHECK(g.origin.heightM() == 40.0);
	REQUIRE(g.landmarks.size() == ref.landmarks.size());
	// Same landmarks, same geodetic positions, other frame.
	for (std::size_t i = 0; i < g.landmarks.size(); ++i)
	{
		const auto a = ref.origin.toGeodetic({ref.landmarks[i].x, ref.landmarks[i].y, 0});
		const auto b = g.origin.toLocal({a.lat_deg, a.lon_deg, 40.0});
		CHECK(g.landmarks[i].x == Approx(b.x).margin(1e-3));
		CHECK(g.landmarks[i].y == Approx(b.y).margin(1e-3));
	}
}

namespace
{
// The row-line fixture's design (tests/map/data/README.md).
const GeoOrigin kFixtureOrigin(52.05, -2.71, 0.0);
constexpr double kBearing = 37.0 * M_PI / 180.0;
const rows::P2 kDir{std::sin(kBearing), std::cos(kBearing)};
const rows::P2 kNormal{std::cos(kBearing), -std::sin(kBearing)};

rows::P2 designPoint(int row, double along)
{
	const double off = (row - 1) * 2.4;
	return {along * kDir.x + off * kNormal.x, along * kDir.y + off * kNormal.y};
}

/** Expected landmarks of row k for trunk spacing s and clearance c, in order. */
std::vector<std::pair<rows::P2, LandmarkClass>> expectedRow(int row, double spacing, double clearance)
{
	const std::vector<double> posts = row <= 8 ? std::vector<double>{0, 1, 7, 13, 19, 25, 26} : std::vector<double>{0, 1, 7, 13, 14};
	std::vector<std::pair<rows::P2, LandmarkClass>> out;
	for (std::size_t i = 0; i < posts.size(); ++i)
	{
		out.push_back({designPoint(row, posts[i]), LandmarkClass::Pole});
		if (i + 1 == posts.size()) break;
		const double span = posts[i + 1] - posts[i];
		// independent of trunkOffsetsInSpan: spans are 6 m (trunks) or 1 m (none)
		if (span < 2 * clearance) continue;
		const int n = static_cast<int>(std::floor((span - 2 * clearance) / spacing + 1e-9)) + 1;
		for (int k = 0; k < n; ++k) out.push_back({designPoint(row, posts[i] + span / 2 + (k - (n - 1) / 2.0) * spacing), LandmarkClass::Trunk});
	}
	return out;
}

void checkRowLineMap(const MapGeometry& g, double spacing, double clearance)
{
	std::vector<std::string> names;
	for (int k = 1; k <= 10; ++k) names.push_back("R" + std::to_string(k));
	REQUIRE(g.rowNames == names);
	std::size_t expectedTotal = 0;
	double worst = 0;
	for (int r = 0; r < 10; ++r)
	{
		const auto exp = expectedRow(r + 1, spacing, clearance);
		const auto got = rowOf(g, r);
		REQUIRE(got.size() == exp.size());
		expectedTotal += exp.size();
		for (std::size_t i = 0; i < exp.size(); ++i)
		{
			CHECK(got[i]->cls == exp[i].second);
			worst = std::max(worst, std::hypot(got[i]->x - exp[i].first.x, got[i]->y - exp[i].first.y));
		}
	}
	CHECK(worst < 1e-3);
	CHECK(g.landmarks.size() == expectedTotal);
	checkWallsJoinConsecutiveLandmarks(g);
}
}  // namespace

TEST_CASE("SurveyMapBuilder: row-line survey, trunks interpolated between the posts", "[map][survey][rowlines]")
{
	SurveyConfig cfg;
	cfg.origin = GeodeticPoint{kFixtureOrigin.latDeg(), kFixtureOrigin.lonDeg(), 0.0};
	BuildReport report;
	const MapGeometry g = buildMapFromSurvey(kRowLines, cfg, &report);
	CHECK(report.warnings.empty());
	CHECK(report.lineFeatures == 10);
	CHECK(report.linePosts == 66);
	CHECK(report.interpolatedTrunks == 144);
	checkRowLineMap(g, 1.4, 0.6);

	// Numbers by hand: 8 rows of 7 posts + 4 spans x 4 trunks, 2 rows of 5 posts + 2 x 4.
	const auto lm = countByClass(g.landmarks);
	CHECK(lm.at(LandmarkClass::Pole) == 66);
	CHECK(lm.at(LandmarkClass::Trunk) == 144);
	const auto wc = countByClass(g.walls);
	CHECK(g.walls.size() == 200);
	CHECK(wc.at(LandmarkClass::Pole) == 92);  // per 6 m span 2 (post-trunk), per 1 m end span 1
	CHECK(wc.at(LandmarkClass::Trunk) == 108);
	// Row R3, first 6 m span: trunks 0.9, 2.3, 3.7, 5.1 m after the post at 1 m.
	const auto r3 = rowOf(g, 2);
	const auto p = designPoint(3, 1.0 + 0.9);
	CHECK(r3[2]->x == Approx(p.x).margin(1e-3));
	CHECK(r3[2]->y == Approx(p.y).margin(1e-3));
	CHECK(r3[2]->id == "R3/trunk0");
	CHECK(r3[0]->id == "R3/post0");

	// Other spacing / clearance: 1.2 m and 0.6 m gives 5 trunks per span (0.6 ... 5.4 m).
	cfg.rowLines.trunkSpacing = 1.2;
	const MapGeometry g12 = buildMapFromSurvey(kRowLines, cfg);
	checkRowLineMap(g12, 1.2, 0.6);
	CHECK(countByClass(g12.landmarks).at(LandmarkClass::Trunk) == 8 * 4 * 5 + 2 * 2 * 5);

	// Default origin (centroid of the vertices): the same map, translated.
	const MapGeometry gc = buildMapFromSurvey(kRowLines, SurveyConfig{});
	REQUIRE(gc.landmarks.size() == g.landmarks.size());
	const auto o = kFixtureOrigin.toLocal({gc.origin.latDeg(), gc.origin.lonDeg(), 0.0});
	for (std::size_t i = 0; i < g.landmarks.size(); ++i)
	{
		CHECK(gc.landmarks[i].x + o.x == Approx(g.landmarks[i].x).margin(1e-3));
		CHECK(gc.landmarks[i].y + o.y == Approx(g.landmarks[i].y).margin(1e-3));
	}
}

TEST_CASE("SurveyMapBuilder: row-line survey as GeoPackage (UTM 30N), Shapefile and CSV with WKT", "[map][survey][rowlines]")
{
	SurveyConfig cfg;
	cfg.origin = GeodeticPoint{kFixtureOrigin.latDeg(), kFixtureOrigin.lonDeg(), 0.0};
	const Survey s = readSurvey(kRowLines);
	struct Variant
	{
		std::string driver, file, crs;
		std::vector<std::string> options;
	};
	for (const auto& v : std::vector<Variant>{
			 {"GPKG", "rowlines_utm.gpkg", "EPSG:32630", {}},
			 {"ESRI Shapefile", "rowlines.shp", "EPSG:4326", {}},
			 {"CSV", "rowlines_wkt.csv", "", {"GEOMETRY=AS_WKT"}}})
	{
		INFO(v.driver);
		const std::string path = tmp(v.file);
		rewriteSurvey(s, path, v.driver, v.crs, {"row_id"}, v.options);
		BuildReport report;
		const MapGeometry g = buildMapFromSurvey(path, cfg, &report);
		CHECK(report.lineFeatures == 10);
		checkRowLineMap(g, 1.4, 0.6);
	}
}

TEST_CASE("SurveyMapBuilder: a curved point row at an arbitrary bearing", "[map][survey]")
{
	// 45 m row bending 2 m (radius 127 m), bearing 113 deg, features in scrambled order.
	const GeoOrigin o(41.16, -7.79, 100.0);
	Survey s;
	s.path = "curved.geojson";
	const double b = 113.0 * M_PI / 180.0, R = 127.0, L = 45.0;
	const int n = 31;
	for (int j = 0; j < n; ++j)
	{
		const int i = (j * 7) % n;	// scrambled
		const double phi = (L * i / (n - 1) - L / 2) / R;
		const double u = R * std::sin(phi), v = R * (1 - std::cos(phi));
		const auto g = o.toGeodetic({u * std::sin(b) + v * std::cos(b), u * std::cos(b) - v * std::sin(b), 0});
		SurveyFeature f;
		f.fid = j;
		f.name = "v" + std::to_string(i);
		f.parts = {{g}};
		f.attributes = {{"feature_type", i % 5 == 0 ? "row_post" : "vine"}, {"vine_vine_row_id", "row_7"}, {"row_post_id", "row_7_post_" + std::to_string(i)}};
		s.features.push_back(f);
	}
	SurveyConfig cfg;
	cfg.offRow.distance = 0.05;	 // strict: a straight row line would flag the bend
	BuildReport report;
	const MapGeometry g = buildMapFromSurvey(s, cfg, &report);
	CHECK(report.warnings.empty());
	REQUIRE(g.landmarks.size() == n);
	// in arc order, one way or the other
	const bool fwd = g.landmarks.front().id == "v0";
	for (int i = 0; i < n; ++i) CHECK(g.landmarks[i].id == "v" + std::to_string(fwd ? i : n - 1 - i));
	CHECK(countByClass(g.walls).at(LandmarkClass::Pole) == 12);	 // posts at 0,5,...,30: 2 walls each, 1 at the ends
}

TEST_CASE("SurveyMapBuilder: validation, as errors and as warnings", "[map][survey][errors]")
{
	const Survey base = readSurvey(kRiseholme);
	auto find = [&](Survey& s, const std::string& name) -> SurveyFeature& {
		for (auto& f : s.features)
			if (f.name == name) return f;
		FAIL("no feature " << name);
		return s.features.front();
	};

	SECTION("duplicate landmark")
	{
		Survey s = base;
		SurveyFeature dup = find(s, "ROW02VINE05");
		dup.fid = 999;
		dup.name = "ROW02VINE05b";
		dup.parts[0][0].lat_deg += 0.03 / 111000.0;	 // 3 cm north
		s.features.push_back(dup);
		const std::string e = errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); });
		CHECK(contains(e, kRiseholme + ": duplicate landmarks 0.030 m apart (threshold 0.100 m)"));
		CHECK(contains(e, "feature FID 16 (ROW02VINE05)"));
		CHECK(contains(e, "feature FID 999 (ROW02VINE05b)"));
		SurveyConfig warn;
		warn.duplicates.policy = CheckPolicy::Warn;
		BuildReport r;
		const MapGeometry g = buildMapFromSurvey(s, warn, &r);
		CHECK(r.droppedDuplicates == 1);
		REQUIRE(r.warnings.size() == 1);
		CHECK(contains(r.warnings[0], "the second is dropped"));
		CHECK(g.landmarks.size() == 160);
		CHECK(g.walls.size() == 150);
		// --strict turns it back into an error
		warn.makeStrict();
		CHECK_THROWS_AS(buildMapFromSurvey(s, warn), spf::Error);
	}
	SECTION("landmark off its row")
	{
		Survey s = base;
		find(s, "ROW03VINE05").parts[0][0].lon_deg += 0.9 / 66700.0;  // ~0.9 m east, across the row
		const std::string e = errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); });
		CHECK(contains(e, kRiseholme + ": feature FID "));
		CHECK(contains(e, "(ROW03VINE05) is 0."));
		CHECK(contains(e, "m off the line fitted through the row (row 'row_3', threshold 0.500 m)"));
		SurveyConfig warn;
		warn.offRow.policy = CheckPolicy::Warn;
		BuildReport r;
		const MapGeometry g = buildMapFromSurvey(s, warn, &r);
		CHECK(r.warnings.size() == 1);
		CHECK(g.landmarks.size() == 160);
	}
	SECTION("row with a single landmark")
	{
		Survey s = base;
		SurveyFeature lone = find(s, "ROW10VINE12");
		lone.fid = 500;
		lone.name = "STRAY";
		lone.attributes["vine_vine_row_id"] = "row_11";
		lone.parts[0][0].lon_deg += 3.0 / 66700.0;
		s.features.push_back(lone);
		const std::string e = errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); });
		CHECK(e == kRiseholme + ": row 'row_11' has 1 landmark(s), fewer than 2 (first: feature FID 500 (STRAY))");
		SurveyConfig warn;
		warn.shortRowPolicy = CheckPolicy::Warn;
		BuildReport r;
		const MapGeometry g = buildMapFromSurvey(s, warn, &r);
		CHECK(r.warnings.size() == 1);
		CHECK(g.rowNames.size() == 11);
		CHECK(g.rowNames.back() == "row_11");
		CHECK(g.walls.size() == 150);  // no wall for a lone landmark
	}
	SECTION("unknown class")
	{
		Survey s = base;
		find(s, "ROW04VINE02").attributes["feature_type"] = "tree";
		const std::string e = errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); });
		CHECK(contains(e, "(ROW04VINE02): unknown class 'tree' in attribute 'feature_type'"));
		SurveyConfig warn;
		warn.unknownClassPolicy = CheckPolicy::Warn;
		BuildReport r;
		const MapGeometry g = buildMapFromSurvey(s, warn, &r);
		CHECK(r.skippedFeatures == 1);
		REQUIRE(r.warnings.size() == 1);
		CHECK(contains(r.warnings[0], "skipped 1 feature(s) of unknown class 'tree'"));
		CHECK(g.landmarks.size() == 159);
	}
	SECTION("missing attributes and row ids that do not parse")
	{
		Survey s = base;
		find(s, "ROW05VINE07").attributes.erase("vine_vine_row_id");
		CHECK(contains(errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); }), "(ROW05VINE07): missing attribute 'vine_vine_row_id'"));
		s = base;
		find(s, "ROW05VINE07").attributes.erase("feature_type");
		CHECK(contains(errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); }), "(ROW05VINE07): missing attribute 'feature_type'"));
		s = base;
		find(s, "row_6_post_2").attributes["row_post_id"] = "post 2 of row 6";
		CHECK(contains(
			errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); }),
			"(row_6_post_2): row attribute 'row_post_id' = 'post 2 of row 6' does not match the pattern"));
	}
	SECTION("missing attribute, from a file")
	{
		const std::string p = tmp("noclass.geojson");
		std::ofstream(p) << R"({"type":"FeatureCollection","features":[)"
						 << R"({"type":"Feature","geometry":{"type":"Point","coordinates":[-0.5,53.2]},"properties":{"feature_name":"A","vine_vine_row_id":"row_1"}}]})";
		CHECK(errorOf([&] { buildMapFromSurvey(p, SurveyConfig{}); }) == p + ": feature FID 0 (A): missing attribute 'feature_type'");
	}
	SECTION("row line with a post off the line is impossible, but a surveyed point off it is caught")
	{
		Survey s = readSurvey(kRowLines);
		SurveyFeature extra;
		extra.fid = 77;
		extra.name = "loose";
		// 1.5 m beside row R1's line
		const GeoOrigin o(52.05, -2.71, 0);
		extra.parts = {{o.toGeodetic({10 * kDir.x + 1.5 * kNormal.x, 10 * kDir.y + 1.5 * kNormal.y, 0})}};
		extra.attributes = {{"feature_type", "vine"}, {"vine_vine_row_id", "R1"}};
		s.features.push_back(extra);
		const std::string e = errorOf([&] { buildMapFromSurvey(s, SurveyConfig{}); });
		CHECK(contains(e, "feature FID 77 (loose) is 1.500 m off its row line (row 'R1'"));
	}
}

TEST_CASE("SurveyMapBuilder: a row given as a MultiLineString with a gap", "[map][survey][rowlines]")
{
	// Row R1 of the fixture split into two parts, posts 0,1,7,13 and 19,25,26: the span
	// 13-19 m is not part of any line, so it gets no trunks; the row is one row, ordered
	// along its principal axis, with a pole wall across the gap.
	Survey s = readSurvey(kRowLines);
	SurveyFeature r1;
	for (const auto& f : s.features)
		if (f.attribute("row_id") == std::optional<std::string>("R1")) r1 = f;
	REQUIRE(r1.parts.size() == 1);
	const auto v = r1.parts[0];
	REQUIRE(v.size() == 7);
	r1.parts = {{v.begin(), v.begin() + 4}, {v.begin() + 4, v.end()}};
	s.features = {r1};
	SurveyConfig cfg;
	cfg.origin = GeodeticPoint{kFixtureOrigin.latDeg(), kFixtureOrigin.lonDeg(), 0.0};
	const MapGeometry g = buildMapFromSurvey(s, cfg);
	REQUIRE(g.rowNames == std::vector<std::string>{"R1"});
	REQUIRE(g.landmarks.size() == 7 + 3 * 4);
	std::vector<double> along;
	std::string pattern;
	for (const auto& l : g.landmarks)
	{
		along.push_back(l.x * kDir.x + l.y * kDir.y);
		pattern += l.cls == LandmarkClass::Pole ? 'P' : 't';
	}
	const bool fwd = along.back() > along.front();
	for (std::size_t i = 0; i + 1 < along.size(); ++i) CHECK((fwd ? along[i + 1] - along[i] : along[i] - along[i + 1]) > 0.5);
	CHECK((pattern == "PPttttPttttPPttttPP"));
	CHECK(g.walls.size() == 18);
	// the gap wall joins the posts at 13 m and 19 m
	bool gap = false;
	for (const auto& w : g.walls)
		gap |= w.cls == LandmarkClass::Pole && std::abs(std::hypot(w.x1 - w.x0, w.y1 - w.y0) - 6.0) < 1e-3;
	CHECK(gap);
}

TEST_CASE("SurveyMapBuilder: row ends continued by their end assemblies", "[map][survey]")
{
	const MapGeometry plain = buildMapFromSurvey(kRiseholme, SurveyConfig{});
	SurveyConfig cfg;
	cfg.endAssemblyLength = 0.8;
	BuildReport report;
	const MapGeometry g = buildMapFromSurvey(kRiseholme, cfg, &report);

	// The assemblies are not surveyed: the local frame stays where the survey puts it.
	CHECK(g.origin == plain.origin);
	CHECK(report.endAssemblies == 20);
	REQUIRE(g.landmarks.size() == plain.landmarks.size() + 20);
	checkWallsJoinConsecutiveLandmarks(g);
	for (int r = 0; r < static_cast<int>(g.rowNames.size()); ++r)
	{
		const auto before = rowOf(plain, r);
		const auto after = rowOf(g, r);
		REQUIRE(after.size() == before.size() + 2);
		// The surveyed landmarks keep their order and positions between the two assemblies.
		for (std::size_t i = 0; i < before.size(); ++i) CHECK(after[i + 1]->id == before[i]->id);
		const Landmark& first = *before.front();
		const Landmark& last = *before.back();
		const double span = std::hypot(last.x - first.x, last.y - first.y);
		const double ux = (last.x - first.x) / span, uy = (last.y - first.y) / span;
		const Landmark& start = *after.front();
		const Landmark& end = *after.back();
		CHECK(start.cls == LandmarkClass::Pole);
		CHECK(end.cls == LandmarkClass::Pole);
		CHECK(start.id == g.rowNames[r] + ":end_assembly_start");
		CHECK(end.id == g.rowNames[r] + ":end_assembly_end");
		// 0.8 m beyond the outermost landmark, on the line through the two outermost ones.
		CHECK(start.x == Approx(first.x - 0.8 * ux).margin(1e-9));
		CHECK(start.y == Approx(first.y - 0.8 * uy).margin(1e-9));
		CHECK(end.x == Approx(last.x + 0.8 * ux).margin(1e-9));
		CHECK(end.y == Approx(last.y + 0.8 * uy).margin(1e-9));
	}
	// The walls to the assemblies are pole walls: two more per row.
	CHECK(countByClass(g.walls)[LandmarkClass::Pole] == countByClass(plain.walls)[LandmarkClass::Pole] + 20);
	CHECK(countByClass(g.walls)[LandmarkClass::Trunk] == countByClass(plain.walls)[LandmarkClass::Trunk]);
}
