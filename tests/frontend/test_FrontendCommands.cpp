#include <catch2/catch.hpp>

#include <array>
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
