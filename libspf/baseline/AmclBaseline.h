#pragma once
// The AMCL baseline: MRPT's CMonteCarloLocalization2D on an occupancy grid with the
// likelihood-field sensor model, KLD-adaptive sample size and the odometry motion model, with
// ROS amcl's default parameters; LiDAR + odometry only. Initialised from the first degraded
// GPS fix and its stated sigma (or a box), never from ground truth.

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"

namespace spf
{
struct AmclOptions
{
	// KLD sampling (ROS amcl: min/max_particles, kld_err, kld_z = 0.99 -> delta 0.01)
	unsigned minParticles = 100, maxParticles = 5000;
	double kldEpsilon = 0.01, kldDelta = 0.01;
	double kldBinXY = 0.5, kldBinPhiDeg = 10.0;
	// Likelihood field (ROS amcl: laser_max_beams, laser_sigma_hit, laser_z_hit, laser_z_rand,
	// laser_likelihood_max_dist)
	unsigned maxBeams = 30;
	double sigmaHit = 0.2, zHit = 0.95, zRandom = 0.05, likelihoodMaxDist = 2.0;
	// Odometry motion model (ROS amcl: odom_alpha1..4: rot<-rot, rot<-trans, trans<-trans,
	// trans<-rot) -> MRPT's Gaussian model
	double alpha1 = 0.2, alpha2 = 0.2, alpha3 = 0.2, alpha4 = 0.2;
	// Filter updates only after this much motion (ROS amcl: update_min_d, update_min_a)
	double updateMinD = 0.2, updateMinA = M_PI / 6;

	// Initialisation
	enum class Init
	{
		Gps,  //!< N(first GPS fix, sigma^2 I), heading uniform unless initYawDeg is set
		Box	  //!< uniform in [x0,x1]x[y0,y1], heading uniform unless initYawDeg is set
	} init = Init::Gps;
	double gpsUere = 1.0;  //!< sigma = HDOP x this when a fix carries no stated sigma [m]
	std::optional<GeoOrigin> origin;  //!< the grid's local frame (needed for Init::Gps)
	double boxX0 = 0, boxX1 = 0, boxY0 = 0, boxY1 = 0;
	std::optional<double> initYawDeg;  //!< known initial heading (then +- initYawSigmaDeg)
	/** Init::Gps without initYawDeg: wait until the GPS track is this far from its first fix,
	 * then start at that fix with the chord's heading, sigma atan(2 sigma_gps / distance)
	 * (causal: only past fixes). 0: start at the first fix with a uniform heading [m]. */
	double gpsHeadingDistance = 8.0;
	double initYawSigmaDeg = 15.0;	//!< ROS amcl's default initial_cov_aa: (pi/12)^2

	std::uint64_t seed = 1;
};

struct AmclResult
{
	std::vector<TumPose> trajectory;  //!< one pose per frame with a scan, from initialisation on
	std::size_t frames = 0, updates = 0;
	double initStamp = 0, initX = 0, initY = 0, initSigma = 0;
	std::optional<double> initYawDeg, initYawSigmaDeg;	//!< the heading used at initialisation
	std::size_t minParticles = 0, maxParticles = 0;
	double meanParticles = 0;
	double seconds = 0;
};

/** Runs the filter over the frames (in order). `progress` (optional) is called every 100 frames.
 * Throws spf::Error if there is no GPS fix to initialise from (Init::Gps), no origin for it, or
 * no odometry. */
AmclResult runAmcl(
	const mrpt::maps::COccupancyGridMap2D::Ptr& grid, const std::vector<RawlogFrame>& frames,
	const AmclOptions& opts, void (*progress)(std::size_t done, std::size_t total) = nullptr);
}  // namespace spf
