#pragma once
// A simulation scenario: world clutter, trajectory and events, sensors, survey export and
// outputs, read from one YAML file (cfg/sim/*.yaml; docs/simulator.md lists every key).

#include <string>
#include <vector>

#include "libspf/sim/CameraSim.h"
#include "libspf/sim/GpsSim.h"
#include "libspf/sim/LidarSim.h"
#include "libspf/sim/OdometrySim.h"
#include "libspf/sim/Site.h"
#include "libspf/sim/Trajectory.h"
#include "libspf/sim/World.h"

namespace spf::sim
{
struct SurveyExportParams
{
	double noiseSigma = 0.0;  //!< survey position noise, 1-sigma per axis [m]
	double removeFraction = 0.0;  //!< fraction of landmarks left out of the survey
	bool removeMiddleOnly = true;  //!< never remove the first and last landmark of a row
};

struct OutputParams
{
	bool dataset = false;  //!< also write OUTDIR/dataset/ in the flat folder layout
	int rawlogCompression = 1;	//!< gzip level of run.rawlog (1 fastest .. 9 smallest)
};

struct Scenario
{
	std::string name;
	std::string path;  //!< the YAML file
	std::string layoutFile;	 //!< default layout (absolute), "" if the scenario names none
	double frameRate = 3.4;	 //!< synchronised frames per second (the real robot's rate)
	double timeOrigin = 1.0e9;	//!< timestamp of the first frame [s], like the importer's
	WorldParams world;
	TrajectoryParams trajectory;
	std::vector<MotionEvent> events;
	LidarParams lidar;
	CameraParams camera;
	GpsParams gps;
	OdometryParams odometry;
	SurveyExportParams survey;
	OutputParams output;
};

/** Reads a scenario; unknown keys and invalid values are errors naming the file and key. */
Scenario loadScenario(const std::string& yamlPath);
}  // namespace spf::sim
