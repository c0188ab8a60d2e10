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

	// --- initialisation from GPS ---
	std::size_t initParticles = 2000;  //!< particles drawn around the first fix
	double initSigmaScale = 2.0;  //!< spread = this x the fix's stated sigma
	double gpsUereIfNoSigma = 2.0;	//!< [m] sigma = HDOP x this, for fixes without a stated sigma

	// --- recovery: re-seed around the GPS when the estimate and the fixes disagree ---
	bool recoveryEnabled = true;
	double recoveryWindowS = 8.0;  //!< mean of the normalised squared GPS residual over this window
	double recoveryThreshold = 6.0;	 //!< ... above which (chi-square, 2 dof per fix) we re-seed
	double recoveryFraction = 0.3;	//!< share of the particles replaced
	double recoveryCooldownS = 5.0;	 //!< minimum time between two re-seedings
	double recoveryHeadingSigmaDeg = 15.0;	//!< heading spread of the re-seeded particles around the estimate

	/** Reads the sections `filter`, `motion`, `init`, `recovery` of a config (missing keys keep
	 * their defaults; unknown keys are errors, named with `where`). */
	void loadFromYaml(const YAML::Node& root, const std::string& where);
};
}  // namespace spf
