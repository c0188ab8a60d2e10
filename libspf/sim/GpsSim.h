#pragma once
// Simulated GPS receiver: the true antenna position degraded by the project's GPS noise models
// (libspf/gps/GpsNoise.h, the same as the importer's), with scripted outages (no fix) and
// offset windows (e.g. a biased fix that puts the robot one row over at the start).

#include <optional>
#include <string>
#include <vector>

#include "libspf/gps/GpsNoise.h"
#include "libspf/obs/GpsFix.h"
#include "libspf/sim/Site.h"
#include "libspf/sim/Trajectory.h"

namespace spf::sim
{
struct GpsWindow
{
	double start = 0, duration = 0;	 //!< [s]
	double along = 0, across = 0;  //!< offset windows: row-frame offset [m]
};

struct GpsParams
{
	bool enabled = true;
	std::string model = "gm";  //!< none | iid:CEP | gm[:key=value,...] (parseGpsNoiseSpec)
	int every = 1;	//!< a fix every N-th frame
	double x = 0, y = 0, z = 1.2;  //!< antenna on the robot base [m]
	int fixQuality = 1;
	std::vector<GpsWindow> outages;	 //!< no fix at all during these
	std::vector<GpsWindow> offsets;	 //!< an added constant offset during these
};

struct SimulatedFix
{
	GpsFix fix;	 //!< what the receiver reports (position + stated sigma)
	double trueEast = 0, trueNorth = 0;	 //!< true antenna position, local ENU [m]
	double east = 0, north = 0;	 //!< reported position, local ENU [m]
	bool outlier = false;
};

class GpsSim
{
   public:
	GpsSim(const GpsParams& params, std::uint64_t seed, const Site& site);
	/** The fix at frame `index`, or nullopt (disabled, not a GPS frame, or an outage). */
	std::optional<SimulatedFix> step(int index, const TruthSample& pose, mrpt::Clock::time_point stamp);
	/** True antenna position of a pose, local ENU. */
	void antenna(const TruthSample& pose, double& east, double& north) const;
	const GpsNoiseParams& noise() const { return m_noise; }

   private:
	GpsParams m_p;
	GpsNoiseParams m_noise;
	GpsNoiseModel m_model;
	const Site& m_site;
};
}  // namespace spf::sim
