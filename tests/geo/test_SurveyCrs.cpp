// CRS declarations GDAL cannot read are dropped by GDAL without an error; the survey reader
// stops instead of reading the coordinates as WGS84 (docs/survey.md).

#include <catch2/catch.hpp>

#include <fstream>

#include "libspf/geo/SurveyReader.h"
#include "libspf/geo/VectorWriter.h"
#include "tests/support/Errors.h"
#include "tests/support/TempPath.h"

using namespace spf;
using spf::test::contains;
using spf::test::errorOf;

namespace
{
std::string tmp(const std::string& name) { return spf::test::scratchPath("test_geo_crs_") + name; }

const char* kFeatures =
	"\"features\": [{\"type\": \"Feature\", \"properties\": {\"row\": \"r1\"}, \"geometry\": "
	"{\"type\": \"Point\", \"coordinates\": [-0.5243, 53.2681]}}]}";
}  // namespace

TEST_CASE("SurveyReader: an empty or unknown GeoJSON crs name stops the build", "[geo][survey][errors]")
{
	for (const std::string name : {"", "EPSG:999999", "not a crs"})
	{
		CAPTURE(name);
		const std::string path = tmp("crs.geojson");
		std::ofstream(path) << "{\"type\": \"FeatureCollection\", \"crs\": {\"type\": \"name\", \"properties\": "
							   "{\"name\": \""
							<< name << "\"}}, " << kFeatures;
		const std::string e = errorOf([&] { readSurvey(path); });
		CHECK(contains(e, path));
		CHECK_FALSE(e.empty());
	}
	// Without a crs member: WGS84, as RFC 7946 says.
	const std::string plain = tmp("nocrs.geojson");
	std::ofstream(plain) << "{\"type\": \"FeatureCollection\", " << kFeatures;
	CHECK(errorOf([&] { readSurvey(plain); }).empty());
}

TEST_CASE("SurveyReader: a Shapefile with a garbage .prj stops the build", "[geo][survey][errors]")
{
	VectorLayerSpec spec;
	spec.driver = "ESRI Shapefile";
	spec.fields = {{"row_id", VectorField::Type::String}};
	const auto path = tmp("garbage.shp");
	writeVectorFile(path, spec, {{{{-2.71, 52.05}, {-2.7099, 52.0501}}, true, {std::string("R1")}}});
	std::ofstream(tmp("garbage.prj")) << "this is not a projection";
	const std::string e = errorOf([&] { readSurvey(path); });
	CHECK(contains(e, path));
	CHECK(contains(e, "garbage.prj"));
}
