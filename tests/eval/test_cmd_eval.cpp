#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <string>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "tests/support/RunCli.h"
#include "tests/support/TempPath.h"

namespace
{
using spf::test::runCli;

std::string tempPath(const std::string& name) { return spf::test::scratchPath("eval_cli_") + name; }

}  // namespace

TEST_CASE("spf eval: JSON results match hand-computed APE and RPE", "[eval][cli]")
{
	// ref along x; estimate 1 m to the left except the last pose (3 m): APE 1, 1, 3.
	std::vector<spf::TumPose> ref, est;
	for (int i = 0; i < 3; ++i) ref.push_back(spf::TumPose::planar(10 + i, i, 0, 0));
	est.push_back(spf::TumPose::planar(10.004, 0, 1, 0));
	est.push_back(spf::TumPose::planar(11.0, 1, 1, 0));
	est.push_back(spf::TumPose::planar(12.0, 2, 3, 0));
	spf::writeTum(tempPath("ref.tum"), ref);
	spf::writeTum(tempPath("est.tum"), est);
	const auto r = runCli(
		"eval --ref " + tempPath("ref.tum") + " --est " + tempPath("est.tum") + " --json " + tempPath("out.json"));
	REQUIRE(r.exitCode == 0);
	CHECK(r.output.find("APE translation") != std::string::npos);
	nlohmann::json j;
	std::ifstream(tempPath("out.json")) >> j;
	CHECK(j["association"]["pairs"] == 3);
	CHECK(j["ape"]["translation_m"]["rmse"].get<double>() == Approx(std::sqrt(11.0 / 3.0)));
	CHECK(j["ape"]["translation_m"]["median"].get<double>() == Approx(1.0));
	// RPE, delta 1 frame: displacements (1,0) vs (1,0) and (1,2): errors 0 and 2.
	CHECK(j["rpe"]["pairs"] == 2);
	CHECK(j["rpe"]["translation_m"]["max"].get<double>() == Approx(2.0));
	CHECK(j["rpe"]["translation_m"]["mean"].get<double>() == Approx(1.0));

	const auto tight = runCli(
		"eval --ref " + tempPath("ref.tum") + " --est " + tempPath("est.tum") + " --t-max-diff 0.001 --json " +
		tempPath("out2.json"));
	REQUIRE(tight.exitCode == 0);
	nlohmann::json j2;
	std::ifstream(tempPath("out2.json")) >> j2;
	CHECK(j2["association"]["pairs"] == 2);
}

TEST_CASE("spf eval: bad input files fail with file and line", "[eval][cli]")
{
	std::ofstream(tempPath("bad.tum")) << "# ok\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n";
	spf::writeTum(tempPath("good.tum"), {spf::TumPose::planar(1, 0, 0, 0), spf::TumPose::planar(2, 1, 0, 0)});
	auto r = runCli("eval --ref " + tempPath("good.tum") + " --est " + tempPath("bad.tum"));
	CHECK(r.exitCode == 1);
	CHECK(r.output.find("eval_cli_bad.tum:3") != std::string::npos);
	r = runCli("eval --ref " + tempPath("missing.tum") + " --est " + tempPath("good.tum"));
	CHECK(r.exitCode == 1);
	CHECK(r.output.find("missing.tum") != std::string::npos);
	std::ofstream(tempPath("empty.tum")) << "# nothing\n";
	r = runCli("eval --ref " + tempPath("empty.tum") + " --est " + tempPath("good.tum"));
	CHECK(r.exitCode == 1);
	CHECK(r.output.find("empty.tum: no poses") != std::string::npos);
	spf::writeTum(tempPath("later.tum"), {spf::TumPose::planar(100, 0, 0, 0)});
	r = runCli("eval --ref " + tempPath("good.tum") + " --est " + tempPath("later.tum"));
	CHECK(r.exitCode == 1);
	CHECK(r.output.find("no matching timestamps") != std::string::npos);
}

namespace
{
/** A 3-row survey (GeoJSON, Riseholme schema): rows at y = -2.5, 0, 2.5 m, x = -5..5 m, about
 * a made-up origin; the map builder's origin is the centroid, i.e. (0, 0) here. */
std::string writeSurvey()
{
	const spf::GeoOrigin origin(45.0, 7.0, 0.0);
	std::string features;
	for (int r = 0; r < 3; ++r)
		for (int k = -5; k <= 5; ++k)
		{
			const auto g = origin.toGeodetic({double(k), 2.5 * (r - 1), 0.0});
			char buf[512];
			std::snprintf(
				buf, sizeof buf,
				R"({"type":"Feature","properties":{"feature_type":"vine","vine_vine_row_id":"row_%d",)"
				R"("feature_name":"ROW%02dVINE%02d"},"geometry":{"type":"Point","coordinates":[%.10f,%.10f]}})",
				r + 1, r + 1, k + 6, g.lon_deg, g.lat_deg);
			if (!features.empty()) features += ",\n";
			features += buf;
		}
	const auto path = tempPath("survey.geojson");
	std::ofstream(path) << "{\"type\":\"FeatureCollection\",\"features\":[\n" << features << "\n]}\n";
	return path;
}
}  // namespace

TEST_CASE("spf eval --map: corridor metrics from a survey", "[eval][cli]")
{
	// GT down the corridor between rows 2 and 3 (y = 1.2, nearest to row 2) and 2 m into the headland; the
	// estimate 0.2 m off, and one corridor over at x = 0 and x = 1.
	std::vector<spf::TumPose> ref, est;
	for (int k = -4; k <= 7; ++k)
	{
		ref.push_back(spf::TumPose::planar(100 + k, k, 1.2, 0));
		est.push_back(spf::TumPose::planar(100 + k, k, (k == 0 || k == 1) ? -1.25 : 1.0, 0));
	}
	spf::writeTum(tempPath("vref.tum"), ref);
	spf::writeTum(tempPath("vest.tum"), est);
	const auto r = runCli(
		"eval --ref " + tempPath("vref.tum") + " --est " + tempPath("vest.tum") + " --map " + writeSurvey() +
		" --json " + tempPath("v.json") + " --csv " + tempPath("v.csv"));
	INFO(r.output);
	REQUIRE(r.exitCode == 0);
	nlohmann::json j;
	std::ifstream(tempPath("v.json")) >> j;
	const auto& v = j["vineyard"];
	CHECK(v["poses"] == 12);
	CHECK(v["headland_poses"] == 2);  // x = 6, 7
	CHECK(v["corridor"]["wrong_episodes"] == 1);
	CHECK(v["corridor"]["wrong_poses"] == 2);
	CHECK(v["corridor"]["wrong_length_m"].get<double>() == Approx(2.0).margin(1e-3));
	CHECK(v["corridor"]["correct_fraction"].get<double>() == Approx(0.8));
	CHECK(v["corridor"]["cross_track_error_m"]["median"].get<double>() == Approx(0.2).margin(1e-3));
	CHECK(v["published"]["cross_track_to_row_line_m"]["min"].get<double>() == Approx(1.0).margin(1e-3));
	std::ifstream csv(tempPath("v.csv"));
	std::string header;
	std::getline(csv, header);
	CHECK(header == "t,ref_x,ref_y,ref_z,est_x,est_y,est_z,ape_m,gt_corridor,est_corridor,headland");

	// The same from a saved semantic wall map instead of the survey.
	spf::CSemanticWallMap(spf::buildMapFromSurvey(writeSurvey(), spf::SurveyConfig{})).saveToFile(tempPath("v.map.gz"));
	const auto fromMap = runCli(
		"eval --ref " + tempPath("vref.tum") + " --est " + tempPath("vest.tum") + " --map " + tempPath("v.map.gz") +
		" --json " + tempPath("v2.json"));
	REQUIRE(fromMap.exitCode == 0);
	nlohmann::json j2;
	std::ifstream(tempPath("v2.json")) >> j2;
	CHECK(j2["vineyard"]["corridor"] == v["corridor"]);

	const auto bad = runCli(
		"eval --ref " + tempPath("vref.tum") + " --est " + tempPath("vest.tum") + " --map " + tempPath("nomap.geojson"));
	CHECK(bad.exitCode == 1);
	CHECK(bad.output.find("nomap.geojson") != std::string::npos);
}

TEST_CASE("spf eval: NaN, inf and unbounded values are refused before any work", "[eval][cli]")
{
	std::vector<spf::TumPose> poses;
	for (int i = 0; i < 5; ++i) poses.push_back(spf::TumPose::planar(10 + i, i, 0, 0));
	spf::writeTum(tempPath("values_ref.tum"), poses);
	const std::string base = "eval --ref " + tempPath("values_ref.tum") + " --est " + tempPath("values_ref.tum") + " ";
	for (const std::string option :
		 {"--rpe-delta inf", "--rpe-delta 1e30", "--rpe-delta nan", "--recovery-from nan", "--headland-margin nan",
		  "--t-max-diff inf", "--t-offset nan", "--recovery-tolerance -1", "--rpe-delta 1.5"})
	{
		CAPTURE(option);
		const auto r = runCli(base + option);
		CHECK(r.exitCode != 0);
		CHECK(r.output.find(option.substr(0, option.find(' '))) != std::string::npos);
	}
	// A huge but valid delta (in metres) gives no pose pair: an error, not unbounded memory.
	const auto far = runCli(base + "--rpe-delta 1000 -u m");
	CHECK(far.exitCode == 1);
	CHECK(far.output.find("gives no pose pair") != std::string::npos);
}

TEST_CASE("spf eval: a one-pose estimate says why there is no RPE", "[eval][cli]")
{
	spf::writeTum(tempPath("one_ref.tum"), {spf::TumPose::planar(1, 0, 0, 0), spf::TumPose::planar(2, 1, 0, 0)});
	spf::writeTum(tempPath("one_est.tum"), {spf::TumPose::planar(1, 0, 0, 0)});
	const auto r = runCli("eval --ref " + tempPath("one_ref.tum") + " --est " + tempPath("one_est.tum"));
	CHECK(r.exitCode == 1);
	CHECK(r.output.find("at least 2 poses") != std::string::npos);
}

TEST_CASE("spf eval: outputs on a full disk are errors", "[eval][cli]")
{
	if (!std::filesystem::exists("/dev/full")) return;
	spf::writeTum(tempPath("full_ref.tum"), {spf::TumPose::planar(1, 0, 0, 0), spf::TumPose::planar(2, 1, 0, 0)});
	const std::string base = "eval --ref " + tempPath("full_ref.tum") + " --est " + tempPath("full_ref.tum") + " ";
	for (const std::string option : {"--csv /dev/full", "--json /dev/full"})
	{
		CAPTURE(option);
		const auto r = runCli(base + option);
		CHECK(r.exitCode == 1);
		CHECK(r.output.find("/dev/full: write error") != std::string::npos);
	}
}
