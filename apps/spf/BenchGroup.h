#pragma once
// The `spf bench` subcommand group, shared by the cmd_bench*.cpp files: whichever registers
// first creates it (registration order follows static initialisation, not the file names).
// Also what the whole-command benchmarks share: timing options, best-of-N timing against a
// target, and a scratch output folder.

#include <time.h>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "libspf/core/Error.h"

namespace spf::cli
{
inline CLI::App* benchGroup(CLI::App& app)
{
	for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->get_name() == "bench"; })) return sub;
	CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
	bench->require_subcommand(1);
	return bench;
}

/** CPU time of the process [s]: on a shared machine the wall time also counts other processes. */
inline double processCpuSeconds()
{
	timespec ts{};
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/** How a whole-command benchmark is timed: the best of `repeats` runs against `maxSeconds`. */
struct TimingTarget
{
	int repeats = 1;
	double maxSeconds = 30;
	double bestWall = 1e300, bestCpu = 0;  //!< results of timeBestOf

	/** --repeats and --max-seconds, defaults shown in the help. */
	void addOptions(CLI::App* cmd)
	{
		cmd->add_option("--repeats", repeats, "Timing runs (the best is reported)")
			->check(CLI::PositiveNumber)
			->capture_default_str();
		cmd->add_option("--max-seconds", maxSeconds, "Fail if the best run takes longer [s]")
			->check(CLI::PositiveNumber)
			->capture_default_str();
	}

	/** Runs `run()` `repeats` times; `report(r, wall, cpu)` prints each run. Keeps the fastest. */
	template <class Run, class Report>
	void timeBestOf(Run&& run, Report&& report)
	{
		for (int r = 0; r < repeats; ++r)
		{
			const double cpu0 = processCpuSeconds();
			const auto w0 = std::chrono::steady_clock::now();
			run();
			const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
			const double cpu = processCpuSeconds() - cpu0;
			report(r + 1, wall, cpu);
			if (wall < bestWall) bestWall = wall, bestCpu = cpu;
		}
	}

	/** Prints "target: WHAT < T s: met" (or NOT met) and throws spf::Error when missed. */
	void requireMet(const std::string& bench, const std::string& what) const
	{
		const bool met = bestWall < maxSeconds;
		std::printf("target: %s < %g s: %s\n", what.c_str(), maxSeconds, met ? "met" : "NOT met");
		if (!met)
			throw Error(
				bench + ": " + std::to_string(bestWall) + " s exceeds the target of " + std::to_string(maxSeconds) + " s");
	}
};

/** A scratch folder for a benchmark's outputs (per process), removed however the benchmark ends. */
struct ScratchFolder
{
	std::filesystem::path path;
	explicit ScratchFolder(const std::string& prefix)
		: path(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid())))
	{
		std::filesystem::create_directories(path);
	}
	~ScratchFolder()
	{
		std::error_code ignored;
		std::filesystem::remove_all(path, ignored);
	}
	ScratchFolder(const ScratchFolder&) = delete;
	ScratchFolder& operator=(const ScratchFolder&) = delete;
};
}  // namespace spf::cli
