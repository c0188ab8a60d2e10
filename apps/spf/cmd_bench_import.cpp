// `spf bench import DATASET_DIR`: wall and CPU time of a whole `spf import` (rawlog, ground
// truth and noisy GPS, gm noise), the best of a few runs, against a time target.

#include <cstdio>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "libspf/io/DatasetImporter.h"

namespace
{
struct BenchImportOptions
{
	std::string dataset;
	spf::cli::TimingTarget timing{3, 10.0};
};

void runBenchImport(const BenchImportOptions& b)
{
	const spf::cli::ScratchFolder scratch("spf_bench_import_");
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

	spf::ImportSummary s;
	spf::cli::TimingTarget t = b.timing;
	t.timeBestOf([&] { s = spf::importDataset(o); }, [&](int r, double wall, double cpu) {
		std::printf("  run %d: %zu frames, %.3f s wall, %.3f s CPU\n", r, s.written, wall, cpu);
	});
	std::printf("import of %s: %zu frames (%zu LiDAR beams), best of %d: %.3f s wall (%.0f frames/s), %.3f s CPU\n",
				b.dataset.c_str(), s.written, s.beams, t.repeats, t.bestWall, double(s.written) / t.bestWall, t.bestCpu);
	t.requireMet("bench import", "whole import");
}

void setupBenchImport(CLI::App& app)
{
	auto o = std::make_shared<BenchImportOptions>();
	auto* cmd = spf::cli::benchGroup(app)->add_subcommand(
		"import", "Time of a whole dataset import (rawlog + ground truth + gm noisy GPS) against a target");
	cmd->add_option("DATASET_DIR", o->dataset, "Folder with data.csv")->required();
	o->timing.addOptions(cmd);
	cmd->callback([o] { runBenchImport(*o); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBenchImport)
