// `spf bench import DATASET_DIR`: wall and CPU time of a whole `spf import` (rawlog, ground
// truth and noisy GPS, gm noise), the best of a few runs, against a time target.

#include <time.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "libspf/core/Error.h"
#include "libspf/io/DatasetImporter.h"

namespace
{
namespace fs = std::filesystem;

struct BenchImportOptions
{
	std::string dataset;
	int repeats = 3;
	double maxSeconds = 10.0;
};

// CPU time of the process [s]: on a shared machine the wall time also counts other processes.
double processCpuSeconds()
{
	timespec ts{};
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// A scratch folder for the outputs, removed however the benchmark ends.
struct ScratchFolder
{
	fs::path path = fs::temp_directory_path() / ("spf_bench_import_" + std::to_string(::getpid()));
	ScratchFolder() { fs::create_directories(path); }
	~ScratchFolder()
	{
		std::error_code ignored;
		fs::remove_all(path, ignored);
	}
	ScratchFolder(const ScratchFolder&) = delete;
	ScratchFolder& operator=(const ScratchFolder&) = delete;
};

void runBenchImport(const BenchImportOptions& b)
{
	const ScratchFolder scratch;
	spf::ImportOptions o;
	o.datasetDir = b.dataset;
	o.rawlogPath = (scratch.path / "run.rawlog").string();
	o.gtTumPath = (scratch.path / "gt.tum").string();
	o.noisyGpsTumPath = (scratch.path / "noisy_gps.tum").string();
	// The frame of the TUM files does not change the work: the first fix will do.
	const spf::DatasetReader probe(b.dataset, true);
	const auto& first = probe.frames().front().rtk;
	o.origin = spf::GeoOrigin(first.lat_deg, first.lon_deg, 0.0);
	o.originSource = "first fix";
	o.gpsNoise = spf::parseGpsNoiseSpec("gm");
	o.seed = 11;

	double bestWall = 1e300, bestCpu = 0;
	spf::ImportSummary s;
	for (int r = 0; r < b.repeats; ++r)
	{
		const double cpu0 = processCpuSeconds();
		const auto w0 = std::chrono::steady_clock::now();
		s = spf::importDataset(o);
		const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
		const double cpu = processCpuSeconds() - cpu0;
		std::printf("  run %d: %zu frames, %.3f s wall, %.3f s CPU\n", r + 1, s.written, wall, cpu);
		if (wall < bestWall) bestWall = wall, bestCpu = cpu;
	}
	std::printf("import of %s: %zu frames (%zu LiDAR beams), best of %d: %.3f s wall (%.0f frames/s), %.3f s CPU\n",
				b.dataset.c_str(), s.written, s.beams, b.repeats, bestWall, double(s.written) / bestWall, bestCpu);
	std::printf("target: whole import < %g s: %s\n", b.maxSeconds, bestWall < b.maxSeconds ? "met" : "NOT met");
	if (!(bestWall < b.maxSeconds))
		throw spf::Error("bench import: " + std::to_string(bestWall) + " s exceeds the target of " +
						 std::to_string(b.maxSeconds) + " s");
}

void setupBenchImport(CLI::App& app)
{
	auto o = std::make_shared<BenchImportOptions>();
	auto* cmd = spf::cli::benchGroup(app)->add_subcommand(
		"import", "Time of a whole dataset import (rawlog + ground truth + gm noisy GPS) against a target");
	cmd->add_option("DATASET_DIR", o->dataset, "Folder with data.csv")->required();
	cmd->add_option("--repeats", o->repeats, "Timing runs (the best is reported)")
		->check(CLI::PositiveNumber)
		->capture_default_str();
	cmd->add_option("--max-seconds", o->maxSeconds, "Fail if the best run takes longer [s]")
		->check(CLI::PositiveNumber)
		->capture_default_str();
	cmd->callback([o] { runBenchImport(*o); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBenchImport)
