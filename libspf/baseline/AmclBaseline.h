#pragma once
// The AMCL baseline: a re-implementation of nav2_amcl (ROS 2's amcl, itself ROS 1's amcl) on an
// occupancy grid, LiDAR + odometry only, with its algorithm and parameter names:
//   - the "diff" odometry motion model with odom alpha1..alpha4 (AmclMotionModel.h);
//   - the likelihood-field laser model, z_hit / z_rand / sigma_hit / max_beams /
//     laser_likelihood_max_dist (AmclLikelihoodField.h);
//   - a filter update only after update_min_d along either odometry axis or update_min_a of
//     rotation; resampling every resample_interval updates, by KLD sampling (pf_err, pf_z,
//     min/max_particles, bins of 0.5 m x 0.5 m x 10 deg);
//   - recovery by random particles drawn uniformly over the free cells with probability
//     max(0, 1 - w_fast / w_slow) (recovery_alpha_slow / recovery_alpha_fast; 0 = off);
//   - the estimate is the mean of the heaviest particle cluster, refreshed at every
//     resampling; in between the output follows the odometry (amcl's map -> odom transform).
// Optional: AMCL + GNSS, the laser likelihood of every update multiplied by the likelihood of
// the frame's GPS fix, N(fix; particle position, sigma^2 I) with the fix's stated sigma.
// Started from the GPS (never ground truth), from a given pose with its standard deviations,
// or uniformly in a box.

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "libspf/baseline/AmclLikelihoodField.h"
#include "libspf/baseline/AmclMotionModel.h"
#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"

namespace spf
{
struct AmclOptions
{
	// --- nav2_amcl's parameters (defaults: nav2_amcl's own; ros1() gives ROS 1 amcl's)
	unsigned minParticles = 500, maxParticles = 2000;  //!< min_particles, max_particles
	double pfErr = 0.05, pfZ = 0.99;  //!< pf_err, pf_z (used as the normal quantile, as amcl does)
	DiffMotionAlphas alphas;  //!< alpha1..alpha4
	LikelihoodFieldParams laser;  //!< z_hit, z_rand, sigma_hit, max_beams, laser_likelihood_max_dist
	double updateMinD = 0.25, updateMinA = 0.2;	 //!< update_min_d [m], update_min_a [rad]
	unsigned resampleInterval = 1;	//!< resample_interval
	double recoveryAlphaSlow = 0.0, recoveryAlphaFast = 0.0;  //!< recovery_alpha_slow / _fast

	/** ROS 1 amcl's defaults (amcl wiki / amcl_node.cpp): 100..5000 particles, kld_err 0.01,
	 * 30 beams, z_hit 0.95, z_rand 0.05, update_min_d 0.2, update_min_a pi/6, resample every 2. */
	static AmclOptions ros1();

	// --- start
	enum class Init
	{
		Gps,   //!< N(GPS fix, sigma^2 I); heading from the GPS track chord or initYawDeg
		Pose,  //!< N((x, y, yaw), diag(sx^2, sy^2, syaw^2)) (amcl's initial_pose)
		Box	   //!< uniform in [x0,x1]x[y0,y1]; heading from initYawDeg or uniform
	} init = Init::Gps;
	double gpsUere = 1.0;  //!< sigma = HDOP x this when a fix carries no stated sigma [m]
	std::optional<GeoOrigin> origin;  //!< the grid's local frame (needed for GPS start and GNSS)
	double poseX = 0, poseY = 0, poseYawDeg = 0;
	double poseSigmaX = 0.5, poseSigmaY = 0.5;	//!< amcl's initial_cov_xx/yy = 0.5^2
	double boxX0 = 0, boxX1 = 0, boxY0 = 0, boxY1 = 0;
	std::optional<double> initYawDeg;  //!< known initial heading (Gps, Box), +- initYawSigmaDeg
	/** Gps without initYawDeg: wait until the GPS track is this far from its first fix, then
	 * start at that fix with the chord's heading, sigma atan(2 sigma_gps / distance) (causal:
	 * only past fixes). 0: start at the first fix with a uniform heading [m]. */
	double gpsHeadingDistance = 8.0;
	double initYawSigmaDeg = 15.0;	//!< amcl's initial_cov_aa = (pi/12)^2 (also Pose's syaw)

	/** Not amcl: a calibrated correction of the odometry's rotation. Every odometry increment's
	 * rotation is multiplied by this before amcl sees it (1: the odometry as recorded). For
	 * odometry that over-rotates its turns by a known factor k, 1 / k. */
	double odomRotationScale = 1.0;

	/** AMCL + GNSS: weights times the GPS fix likelihood at every update with a fix. */
	bool gnss = false;

	std::uint64_t seed = 1;
};

struct AmclResult
{
	std::vector<TumPose> trajectory;  //!< one pose per frame with a scan, from the start on
	std::size_t frames = 0, updates = 0, resamplings = 0, gnssUpdates = 0;
	std::size_t randomParticles = 0;  //!< drawn by the recovery
	std::size_t particleUpdates = 0;  //!< sum over updates of the particles weighted
	double initStamp = 0, initX = 0, initY = 0, initSigma = 0;
	std::optional<double> initYawDeg, initYawSigmaDeg;	//!< the heading used at the start
	std::size_t minParticles = 0, maxParticles = 0;
	double meanParticles = 0;
	double seconds = 0, cpuSeconds = 0;	 //!< the filter (not the reading), wall and CPU of this thread
};

/** Runs the filter over the frames (in order). `progress` (optional) is called every 100 frames.
 * Throws spf::Error if there is no GPS fix to start from (Init::Gps), no origin for it, no
 * odometry or no scan. */
AmclResult runAmcl(
	const mrpt::maps::COccupancyGridMap2D& grid, const std::vector<RawlogFrame>& frames, const AmclOptions& opts,
	void (*progress)(std::size_t done, std::size_t total) = nullptr);

/** Sets a known start (Init::Pose) from x, y, yaw_deg [, sx, sy, syaw_deg]. Throws spf::Error
 * for another number of values. */
void setInitPose(AmclOptions& opts, const std::vector<double>& pose);

/** nav2_amcl's KLD bound (pf_resample_limit): the number of samples needed for `bins`
 * occupied histogram bins, clamped to [minParticles, maxParticles]. */
std::size_t kldSampleLimit(std::size_t bins, const AmclOptions& opts);
}  // namespace spf
