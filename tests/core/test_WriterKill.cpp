// Every writer of spf, killed (SIGKILL) in the middle of writing an output, leaves no file
// under that output's final name. The kill comes from tests/support/KillAtOutput.cpp, preloaded
// into the spf process: at the first write into "<output>.partial", or just before a rename
// to <output>, or just after <output> itself is opened for writing (a writer that writes in
// place, which this test then catches by finding the file). Each case also requires that the
// process was really killed, i.e. that it did write the output it was expected to.

#include <catch2/catch.hpp>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/TempPath.h"

extern char** environ;

namespace
{
namespace fs = std::filesystem;

struct Run
{
	bool killed = false;  //!< ended by SIGKILL
	int exitCode = -1;	//!< when it exited
	std::string note;  //!< what triggered the kill
	std::string log;  //!< stdout + stderr
};

/** Runs `spf args...` in `cwd`; with `killAt` non-empty, the process is killed while writing it. */
Run runSpf(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& killAt = {})
{
	static int counter = 0;
	const fs::path note = spf::test::scratchDir() / ("kill_note_" + std::to_string(++counter));
	const fs::path log = spf::test::scratchDir() / ("kill_log_" + std::to_string(counter));
	fs::remove(note);
	std::vector<std::string> env;
	std::string asan = "verify_asan_link_order=0";
	for (char** e = environ; *e; ++e)
	{
		const std::string kv = *e;
		if (kv.rfind("ASAN_OPTIONS=", 0) == 0) asan = kv.substr(13) + ":" + asan;
		else if (kv.rfind("LD_PRELOAD=", 0) != 0 && kv.rfind("SPF_KILL_", 0) != 0) env.push_back(kv);
	}
	env.push_back("ASAN_OPTIONS=" + asan);
	if (!killAt.empty())
	{
		env.push_back("LD_PRELOAD=" + std::string(SPF_KILL_AT_OUTPUT));
		env.push_back("SPF_KILL_OUTPUT=" + killAt.string());
		env.push_back("SPF_KILL_NOTE=" + note.string());
	}
	std::vector<std::string> argv{SPF_CLI};
	argv.insert(argv.end(), args.begin(), args.end());
	std::vector<char*> cargv, cenv;
	for (auto& a : argv) cargv.push_back(a.data());
	cargv.push_back(nullptr);
	for (auto& e : env) cenv.push_back(e.data());
	cenv.push_back(nullptr);
	const pid_t pid = fork();
	REQUIRE(pid >= 0);
	if (pid == 0)
	{
		if (::chdir(cwd.c_str()) != 0) _exit(126);
		const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
		if (fd >= 0)
		{
			::dup2(fd, 1);
			::dup2(fd, 2);
		}
		::execve(cargv[0], cargv.data(), cenv.data());
		_exit(127);
	}
	int status = 0;
	REQUIRE(::waitpid(pid, &status, 0) == pid);
	Run r;
	r.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
	r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
	std::ifstream n(note), l(log);
	std::getline(n, r.note);
	std::stringstream s;
	s << l.rdbuf();
	r.log = s.str();
	return r;
}

/** Kills `spf args` while it writes `output` (relative to cwd) and checks what is left. */
void checkKilledWriter(const std::vector<std::string>& args, const fs::path& cwd, const std::string& output)
{
	const fs::path final = cwd / output;
	fs::remove(final);
	fs::remove(final.string() + ".partial");
	const Run r = runSpf(args, cwd, final);
	INFO("spf " << args.front() << " killed while writing " << output << ": " << r.note << "\n" << r.log);
	REQUIRE(r.killed);	// else it never wrote `output`
	CHECK(r.note != "open of the final name for writing");
	CHECK_FALSE(fs::exists(final));
}

/** One simulated traverse (with its dataset folder) and the map of its survey, per process. */
const fs::path& simulated()
{
	static const fs::path dir = [] {
		const fs::path d = spf::test::scratchDir() / "kill_sim";
		const Run sim = runSpf(
			{"simulate", "--scenario", std::string(SPF_SOURCE_DIR) + "/cfg/sim/small.yaml", "-o", d.string(), "--seed",
			 "3", "--dataset", "-q"},
			spf::test::scratchDir());
		INFO(sim.log);
		REQUIRE(sim.exitCode == 0);
		const Run map = runSpf({"map", "build", "survey.geojson", "-o", "map.spfmap"}, d);
		INFO(map.log);
		REQUIRE(map.exitCode == 0);
		return d;
	}();
	return dir;
}
}  // namespace

TEST_CASE("Writer kill: spf simulate leaves no partial output under a final name", "[core][cli][faults]")
{
	const fs::path out = spf::test::scratchDir() / "kill_simulate";
	const std::vector<std::string> args{
		"simulate", "--scenario", std::string(SPF_SOURCE_DIR) + "/cfg/sim/small.yaml", "-o", out.string(), "--seed", "3",
		"--dataset", "-q"};
	fs::create_directories(out);
	for (const char* name :
		 {"run.rawlog", "ground_truth.tum", "noisy_gps.tum", "survey.geojson", "world.csv", "summary.json",
		  "dataset/data.csv", "dataset/camera.yaml", "dataset/IMPORT.txt"})
		checkKilledWriter(args, out, name);
}

TEST_CASE("Writer kill: spf map build", "[core][cli][faults]")
{
	checkKilledWriter({"map", "build", "survey.geojson", "-o", "killed.spfmap"}, simulated(), "killed.spfmap");
}

TEST_CASE("Writer kill: spf import (rawlog and ground truth)", "[core][cli][faults]")
{
	// The command the simulator wrote for its dataset folder, run in the simulation's folder.
	std::ifstream in(simulated() / "dataset/IMPORT.txt");
	std::string line, command;
	while (std::getline(in, line))
		if (line.rfind("spf import ", 0) == 0) command = line;
	REQUIRE_FALSE(command.empty());
	std::vector<std::string> args;
	std::istringstream words(command.substr(4));
	for (std::string w; words >> w;) args.push_back(w);
	checkKilledWriter(args, simulated(), "imported.rawlog");
	checkKilledWriter(args, simulated(), "imported_gt.tum");
}

TEST_CASE("Writer kill: spf localize outputs", "[core][cli][faults]")
{
	const std::vector<std::string> args{
		"localize", "-q", "--map", "map.spfmap", "--rawlog", "run.rawlog", "--config",
		std::string(SPF_SOURCE_DIR) + "/cfg/riseholme.yaml", "-o", "loc"};
	for (const char* name : {"loc/trajectory.tum", "loc/steps.csv", "loc/summary.json"})
		checkKilledWriter(args, simulated(), name);
}

TEST_CASE("Writer kill: spf gridmap build", "[core][cli][faults]")
{
	const std::vector<std::string> args{
		"gridmap", "build", "--rawlog", "run.rawlog", "--poses", "ground_truth.tum", "--map", "map.spfmap", "-o", "grid"};
	for (const char* name : {"grid/grid.bin.gz", "grid/grid.png", "grid/grid.json"})
		checkKilledWriter(args, simulated(), name);
}

TEST_CASE("Writer kill: results (spf baseline gps, spf eval --csv/--json)", "[core][cli][faults]")
{
	const std::vector<std::string> gps{"baseline", "gps", "--rawlog", "run.rawlog", "--map", "map.spfmap", "-o", "gps"};
	for (const char* name : {"gps/trajectory.tum", "gps/summary.json"}) checkKilledWriter(gps, simulated(), name);
	const std::vector<std::string> eval{
		"eval", "--ref", "ground_truth.tum", "--est", "noisy_gps.tum", "--csv", "eval.csv", "--json", "eval.json"};
	for (const char* name : {"eval.csv", "eval.json"}) checkKilledWriter(eval, simulated(), name);
}
