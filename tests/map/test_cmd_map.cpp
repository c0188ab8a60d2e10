#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "libspf/geo/SurveyReader.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/Errors.h"
#include "tests/support/RunCli.h"
#include "tests/support/TempPath.h"

using namespace spf;
using spf::test::contains;
using spf::test::runCli;

namespace
{
const std::string kRiseholme = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
const std::string kRowLines = std::string(SPF_SOURCE_DIR) + "/tests/map/data/rowlines.geojson";
std::string tmp(const std::string& name) { return spf::test::scratchPath("test_cli_map_") + name; }
}  // namespace

TEST_CASE("spf map build / info / export on the Riseholme survey", "[map][cli]")
{
	const std::string map = tmp("riseholme.spfmap");
	const auto build = runCli("map build " + kRiseholme + " -o " + map + " --config " + SPF_SOURCE_DIR + "/cfg/survey/riseholme.yaml");
	INFO(build.output);
	REQUIRE(build.exitCode == 0);
	CHECK(contains(build.output, "features: 160 points, 0 row lines"));
	CHECK(contains(build.output, "warnings: 0"));
	CHECK(contains(build.output, "rows: 10\n"));
	// cfg/survey/riseholme.yaml continues each row by its end assemblies: two poles per row.
	CHECK(contains(build.output, "row ends: 20 end-assembly landmarks added, 0.80 m beyond"));
	CHECK(contains(build.output, "landmarks: 180 (trunk 120, pole 60)"));
	CHECK(contains(build.output, "walls: 170 (trunk 90, pole 80)"));
	CHECK(contains(build.output, "wrote " + map));

	const auto info = runCli("map info " + map);
	INFO(info.output);
	REQUIRE(info.exitCode == 0);
	CHECK(contains(info.output, "walls: 170 (trunk 90, pole 80)"));
	CHECK(contains(info.output, "row row_10: 18 landmarks, 17 walls"));

	const auto json = runCli("map info --json " + map, false);
	REQUIRE(json.exitCode == 0);
	const auto j = nlohmann::json::parse(json.output);
	CHECK(j["rows"] == 10);
	CHECK(j["landmarks"]["trunk"] == 120);
	CHECK(j["landmarks"]["pole"] == 60);
	CHECK(j["walls"]["trunk"] == 90);
	CHECK(j["walls"]["pole"] == 80);
	CHECK(j["total_wall_length_m"].get<double>() == Approx(169 + 20 * 0.8).margin(3));

	// The exported walls, read back with GDAL, are the map's walls.
	const std::string geojson = tmp("walls.geojson");
	const auto ex = runCli("map export " + map + " -o " + geojson);
	INFO(ex.output);
	REQUIRE(ex.exitCode == 0);
	CHECK(contains(ex.output, "170 walls"));
	const auto loaded = CSemanticWallMap::loadFromFile(map);
	const MapGeometry& g = loaded->geometry();
	const Survey back = readSurvey(geojson);
	REQUIRE(back.features.size() == 170);
	for (const auto& f : back.features)
	{
		const Wall& w = g.walls.at(std::stoul(*f.attribute("wall_index")));
		CHECK(*f.attribute("class") == className(w.cls));
		CHECK(*f.attribute("row") == g.rowNames.at(w.row));
		const auto a = g.origin.toLocal({f.parts[0][0].lat_deg, f.parts[0][0].lon_deg, g.origin.heightM()});
		const auto b = g.origin.toLocal({f.parts[0][1].lat_deg, f.parts[0][1].lon_deg, g.origin.heightM()});
		CHECK(std::hypot(a.x - w.x0, a.y - w.y0) < 1e-6);
		CHECK(std::hypot(b.x - w.x1, b.y - w.y1) < 1e-6);
	}
	const auto exl = runCli("map export " + map + " -o " + geojson + " --landmarks");
	CHECK(exl.exitCode == 0);
	CHECK(readSurvey(geojson).features.size() == 350);
}

TEST_CASE("spf map build: row-line survey and origin option", "[map][cli]")
{
	const std::string map = tmp("rowlines.spfmap");
	const auto build = runCli("map build " + kRowLines + " -o " + map + " --origin 52.05,-2.71,0");
	INFO(build.output);
	REQUIRE(build.exitCode == 0);
	CHECK(contains(build.output, "10 row lines (66 posts, 144 interpolated trunks)"));
	CHECK(contains(build.output, "walls: 200 (trunk 108, pole 92)"));
	const auto j = nlohmann::json::parse(runCli("map info --json " + map, false).output);
	CHECK(j["origin"]["lat"] == 52.05);
	CHECK(j["origin"]["lon"] == -2.71);
	CHECK(j["total_wall_length_m"].get<double>() == Approx(236).margin(1e-3));
}

TEST_CASE("spf map: bad input exits 1 with a message naming file, feature and reason", "[map][cli][errors]")
{
	const std::string out = tmp("bad.spfmap");
	{
		const auto r = runCli("map build " + tmp("missing.geojson") + " -o " + out);
		CHECK(r.exitCode == 1);
		CHECK(contains(r.output, "error: " + tmp("missing.geojson") + ": cannot read survey: no such file"));
	}
	{
		// Two vines of row_1 at the same place.
		const std::string p = tmp("dup.geojson");
		std::ofstream(p) << R"({"type":"FeatureCollection","features":[)"
						 << R"({"type":"Feature","geometry":{"type":"Point","coordinates":[-0.5,53.2]},"properties":{"feature_name":"A","feature_type":"vine","vine_vine_row_id":"row_1"}},)"
						 << R"({"type":"Feature","geometry":{"type":"Point","coordinates":[-0.5,53.2]},"properties":{"feature_name":"B","feature_type":"vine","vine_vine_row_id":"row_1"}},)"
						 << R"({"type":"Feature","geometry":{"type":"Point","coordinates":[-0.5,53.20002]},"properties":{"feature_name":"C","feature_type":"vine","vine_vine_row_id":"row_1"}}]})";
		const auto r = runCli("map build " + p + " -o " + out);
		CHECK(r.exitCode == 1);
		CHECK(contains(r.output, "error: " + p + ": duplicate landmarks 0.000 m apart"));
		CHECK(contains(r.output, "feature FID 0 (A)"));
		CHECK(contains(r.output, "feature FID 1 (B)"));
		// With a warn policy: builds, warns; --strict makes it an error again.
		const std::string cfg = tmp("warn.yaml");
		std::ofstream(cfg) << "validation:\n  duplicate: {policy: warn}\n";
		const auto w = runCli("map build " + p + " -o " + out + " --config " + cfg);
		CHECK(w.exitCode == 0);
		CHECK(contains(w.output, "warning: duplicate landmarks"));
		CHECK(contains(w.output, "landmarks: 2 (trunk 2, pole 0)"));
		const auto s = runCli("map build " + p + " -o " + out + " --config " + cfg + " --strict");
		CHECK(s.exitCode == 1);
	}
	{
		const auto r = runCli("map build " + kRiseholme + " -o " + out + " --origin 53.2,abc");
		CHECK(r.exitCode == 1);
		CHECK(contains(r.output, "--origin '53.2,abc': 'abc' is not a number"));
	}
	{
		const std::string notMap = tmp("not_a_map.spfmap");
		std::ofstream(notMap) << "hello";
		const auto r = runCli("map info " + notMap);
		CHECK(r.exitCode == 1);
		CHECK(contains(r.output, "error: "));
		CHECK(contains(r.output, notMap));
	}
	{
		const auto r = runCli("map info " + tmp("no_such.spfmap"));
		CHECK(r.exitCode == 1);
		CHECK(contains(r.output, tmp("no_such.spfmap")));
	}
}

TEST_CASE("The committed Riseholme map is the one the survey builds", "[map]")
{
	const auto committed = CSemanticWallMap::loadFromFile(std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme.spfmap");
	const MapGeometry& a = committed->geometry();
	const MapGeometry b = buildMapFromSurvey(kRiseholme, loadSurveyConfig(std::string(SPF_SOURCE_DIR) + "/cfg/survey/riseholme.yaml"));
	CHECK(a.origin == b.origin);
	CHECK(a.rowNames == b.rowNames);
	REQUIRE(a.landmarks.size() == b.landmarks.size());
	for (std::size_t i = 0; i < a.landmarks.size(); ++i)
	{
		CHECK(a.landmarks[i].id == b.landmarks[i].id);
		CHECK(a.landmarks[i].cls == b.landmarks[i].cls);
		CHECK(a.landmarks[i].row == b.landmarks[i].row);
		CHECK(std::hypot(a.landmarks[i].x - b.landmarks[i].x, a.landmarks[i].y - b.landmarks[i].y) < 1e-9);
	}
	REQUIRE(a.walls.size() == b.walls.size());
	for (std::size_t i = 0; i < a.walls.size(); ++i) CHECK(a.walls[i].cls == b.walls[i].cls);
}

TEST_CASE("spf map build: a full disk is an error, and no partial map is left", "[map][cli][errors]")
{
	if (!std::filesystem::exists("/dev/full")) return;
	const auto r = runCli("map build " + kRiseholme + " -o /dev/full");
	CHECK(r.exitCode == 1);
	CHECK(contains(r.output, "/dev/full: write error"));
	// A regular output: written under a temporary name and renamed once complete.
	const std::string out = tmp("atomic.spfmap");
	std::filesystem::remove(out);
	REQUIRE(runCli("map build " + kRiseholme + " -o " + out).exitCode == 0);
	CHECK(std::filesystem::exists(out));
	CHECK_FALSE(std::filesystem::exists(out + ".partial"));
}

TEST_CASE("spf map info --json: a row name that is not UTF-8 is printed, not an exception", "[map][cli][errors]")
{
	MapGeometry g = buildMapFromSurvey(kRiseholme, SurveyConfig{});
	g.rowNames[0] = "row\xff\xfe";
	const std::string path = tmp("latin1.spfmap");
	CSemanticWallMap(g).saveToFile(path);
	const auto r = runCli("map info --json " + path);
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	const auto j = nlohmann::json::parse(r.output);
	CHECK(j["row_list"].size() == g.rowNames.size());
}

TEST_CASE("spf map build: coordinates all zero, all denormal or all at lon 0 are clear errors", "[map][cli][errors]")
{
	// The surveys that once ended in a bare std::bad_alloc: every coordinate 0, every coordinate
	// 5e-324 (denormal), and the Riseholme rows with every longitude 0 (the rows collapse onto
	// one line). Each is refused naming the file and what is wrong, with the default (error)
	// policies and with every validation policy at 'warn', which used to build a one-landmark map.
	const std::string corpus = std::string(SPF_SOURCE_DIR) + "/tests/fuzz/corpus/survey/";
	std::string lon0 = tmp("lon0.geojson");
	{
		std::ifstream in(corpus + "riseholme_3rows.geojson");
		nlohmann::json j;
		in >> j;
		for (auto& f : j["features"]) f["geometry"]["coordinates"][0] = 0.0;
		std::ofstream(lon0) << j.dump();
	}
	const std::string warn = tmp("warn.yaml");
	std::ofstream(warn) << "validation:\n  duplicate: { distance: 0.10, policy: warn }\n"
						   "  off_row: { distance: 0.50, policy: warn }\n  short_row: { min_landmarks: 2, policy: warn }\n";
	const std::string out = tmp("degenerate.spfmap");
	for (const std::string config : {std::string(), " --config " + warn})
	{
		for (const char* name : {"regression_all_zero.geojson", "regression_denormal.geojson"})
		{
			std::filesystem::remove(out);
			const auto r = runCli("map build " + corpus + name + config + " -o " + out);
			INFO(r.output);
			CHECK(r.exitCode == 1);
			CHECK(contains(r.output, std::string("error: ") + corpus + name + ": all 18 landmarks lie within 0.000 m of each other"));
			CHECK(contains(r.output, "the coordinates are degenerate"));
			CHECK_FALSE(contains(r.output, "bad_alloc"));
			CHECK_FALSE(std::filesystem::exists(out));
		}
	}
	const auto r = runCli("map build " + lon0 + " -o " + out);
	INFO(r.output);
	CHECK(r.exitCode == 1);
	CHECK(contains(r.output, "error: " + lon0 + ": duplicate landmarks 0.040 m apart (threshold 0.100 m): feature FID 9 (ROW10VINE04)"));
	CHECK_FALSE(contains(r.output, "the second is dropped"));  // it is an error, nothing is dropped
	CHECK_FALSE(contains(r.output, "bad_alloc"));
}
