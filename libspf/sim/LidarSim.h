#pragma once
// Simulated 2D LiDAR: exact rays against every cylinder that reaches the scan plane, then
// range noise and dropouts. Defaults are the real robot's scanner (360 deg, 1083 beams,
// 0.3-50 m), mounted low.

#include <mrpt/obs/CObservation2DRangeScan.h>

#include <random>
#include <vector>

#include "libspf/io/LidarCsv.h"
#include "libspf/sim/CylinderCaster.h"
#include "libspf/sim/Trajectory.h"
#include "libspf/sim/World.h"

namespace spf::sim
{
struct LidarParams
{
	int beams = 1083;
	double fovDeg = 360;
	double minRange = 0.3, maxRange = 50.0;
	double rangeSigma = 0.01;  //!< Gaussian range noise [m]
	double dropout = 0.005;	 //!< probability that a beam with a target returns nothing
	double x = 0, y = 0, z = 0.3, yawDeg = 0;  //!< mounting on the robot base [m, deg]
	/** false: the recording states the scanner at the base origin (identity sensor pose), as
	 * recordings without published extrinsics are imported: the mount offset is then an error
	 * the localiser does not know about. */
	bool mountKnown = true;
	/** The sensor pose the recording states. */
	mrpt::poses::CPose3D statedMount() const;
};

/** One simulated scan: ranges per beam (metres; no return = maxRange, valid = false). */
struct LidarScan
{
	std::vector<float> ranges;
	std::vector<char> valid;
};

class LidarSim
{
   public:
	LidarSim(const World& world, const LidarParams& params);

	/** Beam angles in the sensor frame (CCW rad), centred on the sensor's +x. */
	const std::vector<double>& beamAngles() const { return m_angles; }
	/** Beam angle spacing [rad]. */
	double increment() const { return m_increment; }

	/** Noise-free first hit of beam `i` from the robot pose (range 0 and false if none). */
	CircleHit trueHit(const TruthSample& pose, int i) const;
	LidarScan scan(const TruthSample& pose, std::mt19937_64& rng) const;
	/** The scan as the dataset layout stores it (no return = max range + 1, like the real
	 * recordings): what the flat folder's CSV holds and what the observation is built from. */
	LidarScanCsv toCsvScan(const LidarScan& scan) const;
	/** The rawlog observation, built by the importer's builder (identical layouts). */
	mrpt::obs::CObservation2DRangeScan::Ptr toObservation(const LidarScan& scan, mrpt::Clock::time_point t) const;
	const LidarParams& params() const { return m_p; }

   private:
	LidarParams m_p;
	CylinderCaster m_caster;
	std::vector<double> m_angles;
	double m_increment = 0;
};
}  // namespace spf::sim
