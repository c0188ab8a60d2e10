// `spf gridmap build`: an occupancy grid from a recording's scans at known (ground-truth)
// poses, for the AMCL baseline.

#include <cstdio>
#include <memory>
#include <string>

#include "CommandRegistry.h"
#include "MapInput.h"
#include "libspf/baseline/OccupancyGridBuilder.h"
#include "libspf/core/Error.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"

namespace
{
struct GridArgs
{
	std::string rawlog, poses, out, map, surveyConfig, origin;
	spf::GridBuildOptions opts;
};

void runBuild(const GridArgs& a)
{
	const auto gt = spf::readTum(a.poses);
	if (gt.empty()) throw spf::Error(a.poses + ": no poses");
	std::fprintf(stderr, "reading %s ...\n", a.rawlog.c_str());
	const auto frames = spf::readRawlogFrames(a.rawlog);
	spf::GridBuildReport rep;
	const auto grid = spf::buildOccupancyGrid(frames, gt, a.opts, &rep);
	spf::GridInfo info;
	info.origin = spf::cli::originFrom(a.origin, a.map, a.surveyConfig);
	info.sourceRawlog = a.rawlog;
	info.sourcePoses = a.poses;
	info.scansInserted = rep.inserted;
	info.scanFingerprints = rep.fingerprints;
	spf::saveGridDirectory(a.out, grid, info);
	std::printf(
		"occupancy grid: %u x %u cells of %.3f m, x [%.1f, %.1f], y [%.1f, %.1f]\n"
		"scans: %zu inserted, %zu without a pose within %g s\n"
		"written: %s/grid.bin.gz, grid.png, grid.json\n",
		grid.getSizeX(), grid.getSizeY(), grid.getResolution(), grid.getXMin(), grid.getXMax(), grid.getYMin(),
		grid.getYMax(), rep.inserted, rep.withoutPose, a.opts.tMaxDiff, a.out.c_str());
}

void setupGridmapCommands(CLI::App& app)
{
	auto* gm = app.add_subcommand("gridmap", "occupancy grids for the AMCL baseline");
	gm->require_subcommand(1);
	auto a = std::make_shared<GridArgs>();
	auto* build = gm->add_subcommand("build", "insert a traverse's scans at its ground-truth poses (known-pose mapping)");
	build->add_option("--rawlog", a->rawlog, "rawlog with the LIDAR scans")->required();
	build->add_option("--poses", a->poses, "ground-truth poses (TUM, map frame)")->required();
	build->add_option("-o,--output", a->out, "grid directory to write")->required();
	build->add_option("--resolution", a->opts.resolution, "cell size [m]")->capture_default_str();
	build->add_option("--t-max-diff", a->opts.tMaxDiff, "max scan-to-pose time difference [s]")->capture_default_str();
	build->add_option("--max-range", a->opts.maxInsertRange, "returns beyond this are not inserted [m]")
		->capture_default_str();
	build->add_flag("--invalid-clears", a->opts.invalidBeamsClear, "beams without a return clear the cells along them");
	build->add_option("--free-certainty", a->opts.freeUpdateCertainty, "certainty of one free-space update (0.5-1)")
		->capture_default_str();
	build->add_option("--map", a->map, "semantic wall map (or survey): records the map frame's georeference with the grid");
	build->add_option("--survey-config", a->surveyConfig, "survey configuration YAML for --map");
	build->add_option("--origin", a->origin, "map frame origin lat,lon[,height] to record with the grid");
	build->callback([a] { runBuild(*a); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupGridmapCommands)
