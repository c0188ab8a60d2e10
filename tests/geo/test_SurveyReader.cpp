#include <catch2/catch.hpp>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "libspf/core/Error.h"
#include "tests/support/Errors.h"
#include "libspf/geo/SurveyReader.h"
#include "libspf/geo/VectorWriter.h"
#include "tests/support/TempPath.h"

using namespace spf;
using spf::test::contains;
using spf::test::errorOf;

namespace
{
const std::string kRiseholme = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";

std::string tmp(const std::string& name) { return spf::test::scratchPath("test_geo_") + name; }

std::string writeText(const std::string& name, const std::string& text)
{
	const std::string p = tmp(name);
	std::ofstream(p) << text;
	return p;
}

const char* kFeatureHeader = R"({"type":"FeatureCollection","features":[)";
}  // namespace

TEST_CASE("SurveyReader: the Riseholme GeoJSON survey", "[geo][survey]")
{
	const Survey s = readSurvey(kRiseholme);
	REQUIRE(s.features.size() == 160);
	CHECK(s.sourceCrs == "WGS 84");
	int vines = 0, posts = 0;
	for (const auto& f : s.features)
	{
		CHECK(f.kind == SurveyFeature::Kind::Points);
		REQUIRE(f.parts.size() == 1);
		const auto t = f.attribute("feature_type");
		REQUIRE(t);
		vines += *t == "vine";
		posts += *t == "row_post";
		CHECK(f.parts[0][0].lat_deg == Approx(53.268).margin(0.01));
		CHECK(f.parts[0][0].lon_deg == Approx(-0.5243).margin(0.01));
	}
	CHECK(vines == 120);
	CHECK(posts == 40);
	// First feature, exactly as in the file: lon -0.52427621, lat 53.26818125 (lon/lat
	// order must not be swapped by the CRS's lat/lon axis order).
	CHECK(s.features[0].name == "ROW01VINE01");
	CHECK(s.features[0].parts[0][0].lon_deg == Approx(-0.52427621).epsilon(1e-12));
	CHECK(s.features[0].parts[0][0].lat_deg == Approx(53.26818125).epsilon(1e-12));
	CHECK(s.features[0].label() == "feature FID 0 (ROW01VINE01)");
}

TEST_CASE("SurveyReader: CSV with lon/lat columns and with a WKT column", "[geo][survey]")
{
	const auto lonlat = writeText(
		"lonlat.csv",
		"feature_name,feature_type,Longitude,Latitude\n"
		"v1,vine,-0.52427621,53.26818125\n"
		"p1,row_post,-0.524277,53.268188\n");
	const Survey a = readSurvey(lonlat);
	REQUIRE(a.features.size() == 2);
	CHECK(a.features[1].name == "p1");
	CHECK(a.features[1].attribute("feature_type") == std::optional<std::string>("row_post"));
	CHECK(a.features[1].parts[0][0].lon_deg == Approx(-0.524277).epsilon(1e-12));
	CHECK(a.features[1].parts[0][0].lat_deg == Approx(53.268188).epsilon(1e-12));

	const auto wkt = writeText(
		"wkt.csv",
		"row_id,WKT\n"
		"R1,\"LINESTRING (-2.71 52.05, -2.7099 52.0501)\"\n"
		"R2,\"MULTIPOINT ((-2.71 52.06), (-2.72 52.07))\"\n");
	const Survey b = readSurvey(wkt);
	REQUIRE(b.features.size() == 2);
	CHECK(b.features[0].kind == SurveyFeature::Kind::Lines);
	REQUIRE(b.features[0].parts.size() == 1);
	REQUIRE(b.features[0].parts[0].size() == 2);
	CHECK(b.features[0].parts[0][1].lon_deg == Approx(-2.7099).epsilon(1e-12));
	CHECK(b.features[0].parts[0][1].lat_deg == Approx(52.0501).epsilon(1e-12));
	CHECK(b.features[1].kind == SurveyFeature::Kind::Points);
	CHECK(b.features[1].parts.size() == 2);

	// Configurable column names.
	const auto custom = writeText("custom.csv", "name,E_deg,N_deg\nq,-1.5,51.5\n");
	SurveyReadOptions opt;
	opt.nameAttribute = "name";
	opt.csvXColumns = {"e_deg"};
	opt.csvYColumns = {"n_deg"};
	const Survey c = readSurvey(custom, opt);
	CHECK(c.features.at(0).parts[0][0].lat_deg == Approx(51.5));
	CHECK(errorOf([&] { readSurvey(custom); }).find("no geometry") != std::string::npos);
}

TEST_CASE("SurveyReader: projected CRS (GeoPackage in UTM 30N) reads back as the same WGS84 points", "[geo][survey]")
{
	const Survey ref = readSurvey(kRiseholme);
	OGRSpatialReference wgs, utm;
	wgs.importFromEPSG(4326);
	utm.importFromEPSG(32630);
	wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
	utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
	std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &utm));
	REQUIRE(ct);
	VectorLayerSpec spec;
	spec.driver = "GPKG";
	spec.crs = "EPSG:32630";
	spec.fields = {{"feature_name", VectorField::Type::String}};
	std::vector<VectorFeatureOut> out;
	for (const auto& f : ref.features)
	{
		double x = f.parts[0][0].lon_deg, y = f.parts[0][0].lat_deg;
		REQUIRE(ct->Transform(1, &x, &y));
		CHECK(x > 600000);	// really easting/northing
		out.push_back({{{x, y}}, false, {f.name}});
	}
	const auto path = tmp("utm.gpkg");
	writeVectorFile(path, spec, out);
	const Survey s = readSurvey(path);
	CHECK(s.sourceCrs == "WGS 84 / UTM zone 30N");
	REQUIRE(s.features.size() == ref.features.size());
	for (std::size_t i = 0; i < s.features.size(); ++i)
	{
		// 1e-9 degrees ~ 0.1 mm
		CHECK(s.features[i].parts[0][0].lat_deg == Approx(ref.features[i].parts[0][0].lat_deg).margin(1e-9));
		CHECK(s.features[i].parts[0][0].lon_deg == Approx(ref.features[i].parts[0][0].lon_deg).margin(1e-9));
	}

	// A CSV without a CRS, in UTM metres: refused as lon/lat, accepted with the assumed CRS.
	std::string csv = "feature_name,x,y\n";
	for (std::size_t i = 0; i < 3; ++i)
	{
		char line[128];
		std::snprintf(line, sizeof line, "%s,%.4f,%.4f\n", ref.features[i].name.c_str(), out[i].xy[0].first, out[i].xy[0].second);
		csv += line;
	}
	const auto utmCsv = writeText("utm.csv", csv);
	const std::string err = errorOf([&] { readSurvey(utmCsv); });
	CHECK(err.find(utmCsv) != std::string::npos);
	CHECK(err.find("FID 1 (ROW01VINE01)") != std::string::npos);
	CHECK(err.find("not WGS84 lon/lat") != std::string::npos);
	SurveyReadOptions opt;
	opt.assumedCrs = "EPSG:32630";
	const Survey a = readSurvey(utmCsv, opt);
	CHECK(a.features[2].parts[0][0].lat_deg == Approx(ref.features[2].parts[0][0].lat_deg).margin(1e-8));
}

TEST_CASE("SurveyReader: Shapefile", "[geo][survey]")
{
	VectorLayerSpec spec;
	spec.driver = "ESRI Shapefile";
	spec.fields = {{"row_id", VectorField::Type::String}};
	const auto path = tmp("rows.shp");
	writeVectorFile(path, spec, {{{{-2.71, 52.05}, {-2.7099, 52.0501}}, true, {std::string("R1")}}});
	const Survey s = readSurvey(path);
	REQUIRE(s.features.size() == 1);
	CHECK(s.features[0].kind == SurveyFeature::Kind::Lines);
	CHECK(s.features[0].attribute("row_id") == std::optional<std::string>("R1"));
	CHECK(s.features[0].parts[0][1].lat_deg == Approx(52.0501).epsilon(1e-12));
}

TEST_CASE("SurveyReader: bad input is an error naming file, feature and reason", "[geo][survey][errors]")
{
	SECTION("no such file")
	{
		const std::string e = errorOf([] { readSurvey(tmp("does_not_exist.geojson")); });
		CHECK(e.find("does_not_exist.geojson") != std::string::npos);
		CHECK(e.find("no such file") != std::string::npos);
	}
	SECTION("not a vector file")
	{
		const auto p = writeText("garbage.geojson", "this is { not json");
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find(p) != std::string::npos);
		CHECK(e.find("cannot read survey") != std::string::npos);
	}
	SECTION("empty survey")
	{
		const auto p = writeText("empty.geojson", std::string(kFeatureHeader) + "]}");
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find(p) != std::string::npos);
		CHECK(e.find("empty survey") != std::string::npos);
	}
	SECTION("unknown CRS: GDAL falls back to WGS84 unless the failure is caught")
	{
		const auto p = writeText(
			"unknown_crs.geojson",
			R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"EPSG:999999"}},"features":[)"
			R"({"type":"Feature","geometry":{"type":"Point","coordinates":[1,2]},"properties":{}}]})");
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find(p) != std::string::npos);
		CHECK(e.find("crs not found") != std::string::npos);
		// The handler is scoped: a second read fails the same way (and a good one still works).
		CHECK(errorOf([&] { readSurvey(p); }) == e);
		CHECK(readSurvey(kRiseholme).features.size() == 160);
	}
	SECTION("unknown assumed CRS")
	{
		const auto p = writeText("plain.csv", "feature_name,lon,lat\na,1,2\n");
		SurveyReadOptions opt;
		opt.assumedCrs = "EPSG:999999";
		const std::string e = errorOf([&] { readSurvey(p, opt); });
		CHECK(e.find("unknown CRS 'EPSG:999999'") != std::string::npos);
	}
	SECTION("a CRS that cannot be georeferenced")
	{
		const auto p = writeText("local.csv", "feature_name,x,y\na,1,2\n");
		SurveyReadOptions opt;
		opt.assumedCrs = R"(LOCAL_CS["site grid",UNIT["metre",1]])";
		const std::string e = errorOf([&] { readSurvey(p, opt); });
		CHECK(e.find("site grid") != std::string::npos);
		CHECK(e.find("neither geographic nor projected") != std::string::npos);
	}
	SECTION("missing coordinates")
	{
		const auto p = writeText(
			"nogeom.geojson", std::string(kFeatureHeader) +
								  R"({"type":"Feature","geometry":{"type":"Point","coordinates":[1,2]},"properties":{"feature_name":"ok"}},)"
								  R"({"type":"Feature","geometry":null,"properties":{"feature_name":"v2"}}]})");
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find(p + ": feature FID 1 (v2): no geometry") != std::string::npos);
	}
	SECTION("non-numeric / NaN coordinates in CSV")
	{
		const auto p = writeText("nan.csv", "feature_name,lon,lat\na,-0.5,53.2\nb,nan,53.2\n");
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find(p + ": feature FID 2 (b): no geometry (missing or unreadable coordinates") != std::string::npos);
	}
	SECTION("NaN coordinates in a GeoPackage")
	{
		VectorLayerSpec spec;
		spec.driver = "GPKG";
		spec.fields = {{"feature_name", VectorField::Type::String}};
		const auto p = tmp("nan.gpkg");
		const double nan = std::numeric_limits<double>::quiet_NaN();
		writeVectorFile(p, spec, {{{{-2.7, 52.0}}, false, {std::string("good")}}, {{{-2.7, 52.0}, {nan, 52.1}}, true, {std::string("bad")}}});
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find(p + ": feature FID 2 (bad): non-finite coordinate (nan, 52.1)") != std::string::npos);
	}
	SECTION("unsupported geometry")
	{
		const auto p = writeText("poly.csv", "feature_name,WKT\nblock,\"POLYGON ((0 0,1 0,1 1,0 0))\"\n");
		const std::string e = errorOf([&] { readSurvey(p); });
		CHECK(e.find("FID 1 (block): unsupported geometry type Polygon") != std::string::npos);
	}
	SECTION("out-of-range latitude")
	{
		const auto p = writeText("range.csv", "feature_name,lon,lat\nfar,10,95\n");
		CHECK(errorOf([&] { readSurvey(p); }).find("FID 1 (far): coordinate (10, 95) is not WGS84 lon/lat") != std::string::npos);
	}
	SECTION("missing attribute")
	{
		const Survey s = readSurvey(kRiseholme);
		const std::string e = errorOf([&] { s.requireAttribute(s.features[3], "row_post_id"); });
		CHECK(e == kRiseholme + ": feature FID 3 (ROW01VINE04): missing attribute 'row_post_id'");
	}
	SECTION("several layers")
	{
		const auto p = tmp("two_layers.gpkg");
		VectorLayerSpec spec;
		spec.driver = "GPKG";
		spec.layerName = "vines";
		writeVectorFile(p, spec, {{{{-2.7, 52.0}}, false, {}}});
		// Append a second layer through the reader's own library (GDAL).
		GDALAllRegister();
		auto* ds = static_cast<GDALDataset*>(GDALOpenEx(p.c_str(), GDAL_OF_VECTOR | GDAL_OF_UPDATE, nullptr, nullptr, nullptr));
		REQUIRE(ds);
		OGRLayer* l = ds->CreateLayer("posts", nullptr, wkbPoint, nullptr);
		OGRFeature f(l->GetLayerDefn());
		OGRPoint pt(-2.71, 52.01);
		f.SetGeometry(&pt);
		REQUIRE(l->CreateFeature(&f) == OGRERR_NONE);
		GDALClose(ds);
		CHECK(errorOf([&] { readSurvey(p); }).find("several non-empty layers (vines, posts)") != std::string::npos);
		SurveyReadOptions opt;
		opt.layer = "posts";
		CHECK(readSurvey(p, opt).features.at(0).parts[0][0].lat_deg == Approx(52.01));
		opt.layer = "nope";
		CHECK(errorOf([&] { readSurvey(p, opt); }).find("no layer named 'nope'") != std::string::npos);
	}
}
