#pragma once
// Every parameter of the particle filter driver (not of the likelihood, which belongs to
// the map, nor of the front-end). Loaded from the `filter`, `motion`, `init` and `recovery`
// sections of a localiser YAML config; defaults are the paper's where it gives one.

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/slam/TKLDParams.h>

#include <string>

namespace YAML
{
class Node;
}

namespace spf
{
struct TLocalizerOptions
{
	TLocalizerOptions();

	// --- filter (MRPT's CParticleFilter + KLD) ---
	mrpt::bayes::CParticleFilter::TParticleFilterOptions pf;  //!< algorithm, resampling, BETA, powFactor
	mrpt::slam::TKLDParams kld;	 //!< sample-size bounds and bins
	bool adaptiveSampleSize = true;	 //!< KLD sampling between kld.KLD_minSampleSize and max
	std::size_t fixedSampleSize = 500;	//!< used when adaptiveSampleSize is false

	// --- motion model ---
	mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
	/** Wheel odometry scale: the translation of every odometry increment is multiplied by
	 * this before the motion model (slip and tyre radius make wheels over- or under-report
	 * distance; the motion model's noise is zero-mean and cannot absorb a bias). */
	double odometryScale = 1.0;

	// --- initialisation from GPS ---
	std::size_t initParticles = 2000;  //!< particles drawn around the first fix
	double initSigmaScale = 2.0;  //!< spread = this x the fix's stated sigma
	double gpsUereIfNoSigma = 2.0;	//!< [m] sigma = HDOP x this, for fixes without a stated sigma
	/** The sigma [m] a fix is used with: its stated one, or gpsUereIfNoSigma without one. */
	double fixSigma(double statedSigma) const { return statedSigma > 0 ? statedSigma : gpsUereIfNoSigma; }
	/** Heading from motion: once odometry has travelled this far [m] since the first fix, the
	 * odometry track is aligned (rigidly) onto the GPS fixes; the particles are weighted by
	 * that heading, and those more than 3 sigma off take a heading drawn from it. <= 0: never
	 * (heading from the filter alone). */
	double headingAlignTravelM = 4.0;
	double headingAlignSigmaDeg = 10.0;	 //!< sigma of that heading measurement [deg]
	/** Ignore the detected landmark centres (the point-landmark term) until the heading from
	 * motion is known: matched from particles of arbitrary heading, they fit somewhere along
	 * the periodic rows and lock the set onto an alias before the GPS can tell. */
	bool landmarksAfterHeading = false;

	// --- row aliasing: corridor "shadow" hypotheses ---
	/** Every step, this share of the particles (the least likely) is replaced by copies of
	 * drawn particles shifted by a whole number of row spacings across the rows: identical
	 * rows give them the same semantic fit, so the GPS alone decides between corridors, and
	 * the right corridor is never lost for lack of particles. 0: off. */
	double aliasingFraction = 0.05;
	int aliasingMaxCorridors = 1;  //!< shifts of 1..this many corridors, either side
	/** Half of the copies are shifted along the rows by one landmark spacing instead (the
	 * trunks repeat along a row as the rows repeat across). */
	bool aliasingAlong = true;
	double aliasingLogWeight = -3.0;  //!< log-weight of a corridor copy relative to its source
	/** log-weight of an along-row copy relative to its source. Along the rows the landmarks
	 * themselves (row ends, gaps, posts) can tell the copies apart; across the rows only the
	 * GPS can, and its slowly drifting bias would pull the whole set into a neighbour
	 * corridor if corridor copies were as cheap. */
	double aliasingAlongLogWeight = -3.0;
	/** false: no copies across the rows, only along them (needs aliasingAlong). Corridors then
	 * change only through the corridor switch or re-seeding: copies across identical rows are
	 * told apart by the GPS alone, and resampled copies leak into the neighbouring corridor. */
	bool aliasingAcross = true;
	/** Corridor switch: the GPS evidence that the estimate's track would fit the fixes better one
	 * row spacing to either side, as a log-likelihood ratio summed over the fixes with
	 * exponential forgetting; above the threshold the whole particle set moves over by that
	 * spacing (if the semantics fit there too). Identical rows leave only the GPS to tell
	 * corridors apart, and its bias wanders over tens of seconds: the forgetting time and the
	 * threshold trade the speed of leaving a wrong corridor against following a GPS bias. */
	bool corridorSwitch = false;
	double corridorSwitchMemoryS = 30.0;  //!< [s] time constant of the forgetting
	double corridorSwitchThreshold = 100.0;	 //!< [nats] evidence needed to switch
	/** The shifted pose's semantic term (log p_obs, per beam) may be at most this much below
	 * the estimate's: no switch into a corridor that does not exist (beyond the outer rows). */
	double corridorSwitchSemanticMargin = 1.0;
	// --- recovery: re-seed around the GPS when the estimate and the fixes disagree ---
	bool recoveryEnabled = true;
	double recoveryWindowS = 8.0;  //!< mean of the normalised squared GPS residual over this window
	double recoveryThreshold = 6.0;	 //!< ... above which (chi-square, 2 dof per fix) we re-seed
	double recoveryFraction = 0.3;	//!< share of the particles replaced (at most half)
	/** Share of the replaced particles that become copies of the set shifted by the whole
	 * number of row spacings nearest to the mean GPS residual (the rest: drawn around the
	 * fix). 0: all drawn around the fix. */
	double recoveryCorridorShare = 0.0;
	/** Compare the median of the window's normalised squared residuals with the threshold
	 * instead of their mean (chi-square with 2 dof: median 1.39, mean 2 when in place). */
	bool recoveryMedian = false;
	double recoveryCooldownS = 5.0;	 //!< minimum time between two re-seedings
	double recoveryHeadingSigmaDeg = 15.0;	//!< heading spread of the re-seeded particles around the estimate
	/** Share of the re-seeded particles that take the estimate's heading reversed: after a
	 * kidnap past a headland turn the robot drives the other way down the rows. */
	double recoveryReverseFraction = 0.0;

	/** Reads the sections `filter`, `motion`, `init`, `recovery` of a config (missing keys keep
	 * their defaults; unknown keys are errors, named with `where`). */
	void loadFromYaml(const YAML::Node& root, const std::string& where);
};
}  // namespace spf
