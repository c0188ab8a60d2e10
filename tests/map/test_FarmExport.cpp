// A farm-management GIS export (rows among blocks, a building, POIs and a drain): the rows
// selected with the survey's where filter (config `where:` or `spf map build --where`), other
// geometries skipped and counted or refused.

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "libspf/geo/SurveyReader.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/Errors.h"
#include "tests/support/RunCli.h"
#include "tests/support/TempPath.h"

using namespace spf;
using spf::test::contains;
using spf::test::runCli;

namespace
{
const std::string kData = std::string(SPF_SOURCE_DIR) + "/tests/map/data/";
const std::string kFarm = kData + "farm_export.geojson";
const std::string kRowLines = kData + "rowlines.geojson";

std::string writeConfig(const std::string& name, const std::string& yaml)
{
	const std::string path = spf::test::scratchPath("farm_") + name + ".yaml";
	std::ofstream(path) << yaml;
	return path;
}

// The rows of rowlines.geojson: the map the export's rows must give.
MapGeometry reference()
{
	SurveyConfig cfg;
	cfg.rowLines.row = {"row_id", ""};
	return buildMapFromSurvey(kRowLines, cfg);
}

void checkSameMap(const MapGeometry& a, const MapGeometry& b)
{
	REQUIRE(a.rowNames == b.rowNames);
	REQUIRE(a.landmarks.size() == b.landmarks.size());
	REQUIRE(a.walls.size() == b.walls.size());
	for (std::size_t i = 0; i < a.landmarks.size(); ++i)
	{
		CHECK(std::hypot(a.landmarks[i].x - b.landmarks[i].x, a.landmarks[i].y - b.landmarks[i].y) < 1e-6);
		CHECK(a.landmarks[i].cls == b.landmarks[i].cls);
	}
}

SurveyConfig farmConfig()
{
	SurveyConfig cfg;
	cfg.read.nameAttribute = "id";
	cfg.rowLines.row = {"id", ""};
	return cfg;
}
}  // namespace

TEST_CASE("farm export: unfiltered, the first non-row feature is an error naming it and the way out", "[map][survey]")
{
	const auto msg = spf::test::errorOf([&] { buildMapFromSurvey(kFarm, farmConfig()); });
	CHECK(contains(msg, kFarm + ": feature FID 0 (B1): unsupported geometry type Multi Polygon"));
	CHECK(contains(msg, "where filter"));
	CHECK(contains(msg, "other_geometries: skip"));
}

TEST_CASE("farm export: where selects the rows, and the map is that of the rows alone", "[map][survey]")
{
	SurveyConfig cfg = farmConfig();
	cfg.read.where = "type = 'row'";
	BuildReport report;
	const MapGeometry g = buildMapFromSurvey(kFarm, cfg, &report);
	CHECK(report.where == "type = 'row'");
	CHECK(report.layerFeatures == 17);
	CHECK(report.selectedFeatures == 10);
	CHECK(report.lineFeatures == 10);
	CHECK(report.pointFeatures == 0);
	CHECK(report.skippedGeometries.empty());
	checkSameMap(g, reference());
	CHECK(g.rowNames.size() == 10);
}

TEST_CASE("farm export: other_geometries skip counts what it skipped, per type", "[map][survey]")
{
	// Only the points of interest and the drain filtered out: blocks and the building remain.
	SurveyConfig cfg = farmConfig();
	cfg.read.where = "type NOT IN ('poi', 'drainage')";
	cfg.read.skipOtherGeometries = true;
	BuildReport report;
	const MapGeometry g = buildMapFromSurvey(kFarm, cfg, &report);
	CHECK(report.selectedFeatures == 13);
	CHECK(report.skippedGeometries == std::map<std::string, std::size_t>{{"Multi Polygon", 2}, {"Polygon", 1}});
	checkSameMap(g, reference());
	// With the policy `error` (the default) the building or a block stops the build.
	cfg.read.skipOtherGeometries = false;
	CHECK_THROWS_WITH(buildMapFromSurvey(kFarm, cfg), Catch::Contains("unsupported geometry type Multi Polygon"));
}

TEST_CASE("survey where filter: bad filters and empty selections are errors", "[map][survey]")
{
	SurveyReadOptions opt;
	opt.where = "type = = 'row'";
	CHECK_THROWS_WITH(readSurvey(kFarm, opt), Catch::Contains(kFarm + ": invalid where filter \"type = = 'row'\""));
	opt.where = "type = 'hedge'";
	CHECK_THROWS_WITH(readSurvey(kFarm, opt), Catch::Contains("the where filter \"type = 'hedge'\" selects none of the 17 features"));
	opt.where = "type = 'block'";
	opt.skipOtherGeometries = true;
	CHECK_THROWS_WITH(readSurvey(kFarm, opt), Catch::Contains("no Point or LineString feature (skipped: 2 Multi Polygon)"));
}

TEST_CASE("spf map build: the farm export built with where: in the config and with --where", "[map][survey][cli]")
{
	const std::string refMap = spf::test::scratchPath("farm_ref.spfmap");
	const std::string byConfig = spf::test::scratchPath("farm_config.spfmap");
	const std::string byOption = spf::test::scratchPath("farm_option.spfmap");
	// 1. the shipped configuration (where: "type = 'row'").
	auto r = runCli("map build " + kFarm + " --config " + kData + "farm_export.yaml -o " + byConfig);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	CHECK(contains(r.output, "where: \"type = 'row'\" selected 10 of 17 features"));
	CHECK(contains(r.output, "features: 0 points, 10 row lines"));
	// 2. a configuration without where, the filter on the command line; the rest skipped.
	const std::string noWhere = writeConfig("nowhere", "id_attribute: id\nrow_lines:\n  row: { attribute: id }\n");
	r = runCli("map build " + kFarm + " --config " + noWhere + " --where \"type <> 'poi' AND type <> 'drainage'\" "
			   "--other-geometries skip -o " + byOption);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	CHECK(contains(r.output, "selected 13 of 17 features"));
	CHECK(contains(r.output, "skipped geometries (other_geometries: skip): 2 Multi Polygon, 1 Polygon"));
	// Without a filter: the error.
	r = runCli("map build " + kFarm + " --config " + noWhere + " -o " + byOption + ".x");
	CHECK(r.exitCode == 1);
	CHECK(contains(r.output, "feature FID 0 (B1): unsupported geometry type Multi Polygon"));
	r = runCli("map build " + kFarm + " --config " + noWhere + " --other-geometries sometimes -o " + byOption + ".x");
	CHECK(r.exitCode == 1);
	CHECK(contains(r.output, "--other-geometries 'sometimes': expected skip or error"));
	// Both maps are the map of the rows alone.
	const std::string rows = writeConfig("rows", "row_lines:\n  row: { attribute: row_id }\n");
	REQUIRE(runCli("map build " + kRowLines + " --config " + rows + " -o " + refMap).exitCode == 0);
	const auto ref = runCli("map info " + refMap, false), a = runCli("map info " + byConfig, false),
			   b = runCli("map info " + byOption, false);
	const auto body = [](const std::string& s) { return s.substr(s.find("rows:")); };
	CHECK(body(a.output) == body(ref.output));
	CHECK(body(b.output) == body(ref.output));
}

TEST_CASE("survey config: where and other_geometries keys", "[map][survey]")
{
	const auto cfg = loadSurveyConfig(writeConfig("keys", "where: \"type = 'row'\"\nother_geometries: skip\n"));
	CHECK(cfg.read.where == "type = 'row'");
	CHECK(cfg.read.skipOtherGeometries);
	CHECK_THROWS_WITH(
		loadSurveyConfig(writeConfig("bad", "other_geometries: maybe\n")), Catch::Contains("other_geometries"));
}
