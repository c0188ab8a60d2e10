#pragma once
// One simulation run: world, motion, sensors and every output file of OUTDIR
// (run.rawlog, ground_truth.tum, noisy_gps.tum, survey.geojson, world.csv, summary.json and
// optionally dataset/). Deterministic: the same site, scenario and seed give identical files.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "libspf/sim/Scenario.h"
#include "libspf/sim/Site.h"

namespace spf::sim
{
struct SimulationSummary
{
	int frames = 0, lidarScans = 0, odometry = 0, gpsFixes = 0, gpsOutageFrames = 0, cameraFrames = 0;
	long detections = 0, falsePositives = 0, confusedDetections = 0;
	long visibleInstances = 0;	//!< landmark instances visible (>= min pixels) in camera frames
	int landmarks = 0, landmarksPresent = 0, surveyed = 0, clutter = 0, corridors = 0;
	double pathLength = 0, duration = 0, travelled = 0;
	double seconds = 0;	 //!< wall-clock generation time
	GeoOrigin groundTruthOrigin;  //!< frame of ground_truth.tum and noisy_gps.tum
	bool groundTruthInMapFrame = false;	 //!< that frame is the default map's of survey.geojson
	std::vector<std::string> warnings;
};

/** Streams derived from the master seed, one per purpose, so that a change in one sensor's
 * configuration leaves the other sensors' noise identical. */
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index = 0);

/** Runs the scenario on the site and writes OUTDIR. `progress(fraction)` (optional) is called
 * now and then. Throws spf::Error for invalid settings or unwritable outputs. */
SimulationSummary runSimulation(
	const Site& site, const Scenario& scenario, std::uint64_t seed, const std::string& outDir,
	const std::function<void(double)>& progress = {});
}  // namespace spf::sim
