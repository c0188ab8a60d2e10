#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string>

namespace
{
// Runs the spf CLI; returns the exit code and the combined output.
int runCli(const std::string& args, std::string& out)
{
	const std::string cmd = std::string(SPF_CLI) + " " + args + " 2>&1";
	FILE* p = popen(cmd.c_str(), "r");
	REQUIRE(p);
	out.clear();
	std::array<char, 4096> buf{};
	while (fgets(buf.data(), int(buf.size()), p)) out += buf.data();
	const int status = pclose(p);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST_CASE("spf bench: the frontend benchmark lives next to the other benchmarks", "[frontend]")
{
	std::string out;
	REQUIRE(runCli("bench --help", out) == 0);
	CHECK_THAT(out, Catch::Contains("frontend"));
	CHECK_THAT(out, Catch::Contains("raycast"));
	REQUIRE(runCli("bench frontend --frames 2 --repeats 1", out) == 0);
	CHECK_THAT(out, Catch::Contains("LiDAR landmark detection"));
	CHECK_THAT(out, Catch::Contains("us CPU/frame"));
	CHECK_THAT(out, Catch::Contains("threshold + NMS + prototype masks"));
}

TEST_CASE("spf frontend eval-lidar: bad inputs are errors naming the file", "[frontend]")
{
	std::string out;
	const std::string survey = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
	CHECK(runCli("frontend eval-lidar --dataset /nonexistent --survey " + survey, out) == 1);
	CHECK_THAT(out, Catch::Contains("/nonexistent"));
	CHECK(runCli("frontend eval-lidar --dataset /tmp --survey /nonexistent.geojson", out) == 1);
	CHECK_THAT(out, Catch::Contains("nonexistent.geojson"));
}

namespace
{
// The number after `key` in `text` (e.g. "mean match error "), NaN when absent.
double numberAfter(const std::string& text, const std::string& key)
{
	const auto p = text.find(key);
	return p == std::string::npos ? std::nan("") : std::atof(text.c_str() + p + key.size());
}
}  // namespace

TEST_CASE("spf frontend eval-lidar on a simulated dataset: exact reference, a known survey shift, halves", "[frontend]")
{
	const std::string out = std::string(SPF_BINARY_DIR) + "/test_eval_lidar_sim";
	std::string log;
	REQUIRE(runCli("simulate --scenario " + std::string(SPF_SOURCE_DIR) + "/cfg/sim/small.yaml -o " + out +
					   " --seed 3 --dataset -q",
				log) == 0);
	const std::string base = "frontend eval-lidar --dataset " + out + "/dataset --survey " + out + "/survey.geojson";
	REQUIRE(runCli(base, log) == 0);
	const double frames = numberAfter(log, "frames evaluated: ");
	const double err = numberAfter(log, "mean match error ");
	INFO(log);
	CHECK(frames > 10);
	CHECK(err < 0.05);  // the simulated pose is exact: only the detector's own error
	CHECK(numberAfter(log, "observable   : recall ") > 70);
	CHECK_THAT(log, Catch::Contains("match error on the observable landmarks: mean"));
	// The row filter takes the simulated survey's row spacing; precision in the surveyed area
	// leaves out only false positives, so it is at least the precision of all detections.
	CHECK(numberAfter(log, "row spacing ") > 1.0);
	CHECK(numberAfter(log, "precision in the surveyed area: ") >= numberAfter(log, "precision    : "));
	REQUIRE(runCli(base + " --survey-margin 100", log) == 0);
	CHECK(numberAfter(log, "precision in the surveyed area: ") == numberAfter(log, "precision    : "));
	CHECK(numberAfter(log, "not judged: ") == 0);
	// Shifting the survey by 0.15 m east moves every match by that much.
	REQUIRE(runCli(base + " --survey-shift 0.15 0", log) == 0);
	const double shifted = numberAfter(log, "mean match error ");
	CHECK(shifted > err + 0.08);
	CHECK(shifted < 0.25);
	// Two halves split the frames.
	REQUIRE(runCli(base + " --last-index 40", log) == 0);
	const double first = numberAfter(log, "frames evaluated: ");
	REQUIRE(runCli(base + " --first-index 41", log) == 0);
	CHECK(first + numberAfter(log, "frames evaluated: ") == frames);
	CHECK(first > 0);
}
