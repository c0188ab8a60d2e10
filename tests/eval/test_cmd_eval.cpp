#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <cmath>
#include <memory>
#include <string>
#include <sys/wait.h>

#include "libspf/io/TumTrajectory.h"

namespace
{
std::string tempPath(const std::string& name) { return std::string(SPF_BINARY_DIR) + "/eval_cli_" + name; }

struct RunResult
{
	int status;
	std::string output;
};

RunResult runCli(const std::string& args)
{
	const std::string cmd = std::string(SPF_CLI) + " " + args + " 2>&1";
	std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), &pclose);
	std::string out;
	std::array<char, 4096> buf{};
	while (std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
	const int status = pclose(p.release());
	return {WEXITSTATUS(status), out};
}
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
	REQUIRE(r.status == 0);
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
	REQUIRE(tight.status == 0);
	nlohmann::json j2;
	std::ifstream(tempPath("out2.json")) >> j2;
	CHECK(j2["association"]["pairs"] == 2);
}

TEST_CASE("spf eval: bad input files fail with file and line", "[eval][cli]")
{
	std::ofstream(tempPath("bad.tum")) << "# ok\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n";
	spf::writeTum(tempPath("good.tum"), {spf::TumPose::planar(1, 0, 0, 0), spf::TumPose::planar(2, 1, 0, 0)});
	auto r = runCli("eval --ref " + tempPath("good.tum") + " --est " + tempPath("bad.tum"));
	CHECK(r.status == 1);
	CHECK(r.output.find("eval_cli_bad.tum:3") != std::string::npos);
	r = runCli("eval --ref " + tempPath("missing.tum") + " --est " + tempPath("good.tum"));
	CHECK(r.status == 1);
	CHECK(r.output.find("missing.tum") != std::string::npos);
	std::ofstream(tempPath("empty.tum")) << "# nothing\n";
	r = runCli("eval --ref " + tempPath("empty.tum") + " --est " + tempPath("good.tum"));
	CHECK(r.status == 1);
	CHECK(r.output.find("empty.tum: no poses") != std::string::npos);
	spf::writeTum(tempPath("later.tum"), {spf::TumPose::planar(100, 0, 0, 0)});
	r = runCli("eval --ref " + tempPath("good.tum") + " --est " + tempPath("later.tum"));
	CHECK(r.status == 1);
	CHECK(r.output.find("no matching timestamps") != std::string::npos);
}
