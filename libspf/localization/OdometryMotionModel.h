#pragma once
// Sampling motion model for wheel odometry with an unknown rotation scale and translation
// scale (a calibration carried by every particle) and noise proportional to the motion, as
// measured on the robot's odometry against RTK (docs/localization.md, "Motion model").

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>

#include "libspf/localization/VineyardParticle.h"

namespace spf
{
struct TOdometryMotionOptions : public mrpt::config::CLoadableOptions
{
	/** Std. dev. of the travelled distance, as a fraction of it. */
	double translation_sigma_per_m = 0.05;
	/** Std. dev. of the sideways slip, as a fraction of the travelled distance. */
	double lateral_sigma_per_m = 0.03;
	double translation_sigma_min = 0.005;  //!< [m] per step, so a standing robot's set stays alive
	/** Std. dev. of the heading change, as a fraction of the (scale-corrected) heading change. */
	double rotation_sigma_per_rad = 0.05;
	/** [deg] heading random walk per sqrt(metre) travelled (wheel slip on uneven ground);
	 * wider than the odometry alone needs (at most 0.8 deg/sqrt(m) between turns on rh_run1): kept
	 * by the first-half protocol (docs/localization.md). */
	double rotation_sigma_per_sqrt_m_deg = 2.0;
	double rotation_sigma_min_deg = 0.1;  //!< [deg] per step
	/** Prior of the rotation scale (true / odometry heading change): mean and std. dev. */
	double rotation_scale_prior = 1.0, rotation_scale_prior_sigma = 0.2;
	/** Random walk of the rotation scale, std. dev. per sqrt(rad turned): the scale is the
	 * slip of a skid-steer turn, so it drifts (with ground and load) only while turning, and a
	 * set that resampled its way down to a few ancestors regains the spread in the next turn.
	 * Straight driving neither changes nor reveals it: a walk per metre let the estimate drift
	 * unobserved along each row (0.62 before a U-turn on rh_run1) and miss the turn by 25 deg. */
	double rotation_scale_walk = 0.02;
	double rotation_scale_min = 0.5, rotation_scale_max = 1.5;	//!< physically plausible range
	/** Prior std. dev. of the translation scale (true / odometry distance; prior mean 1): the
	 * wheel radius and the rolling slip on grass bias every metre the same way, which the
	 * per-step noise above (zero mean) cannot absorb. 0: no translation calibration. */
	double translation_scale_prior_sigma = 0.05;
	/** Random walk of the translation scale, std. dev. per sqrt(metre): ground and load change
	 * the slip slowly. */
	double translation_scale_walk = 0.002;

	void validate() const;
	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void saveToConfigFile(mrpt::config::CConfigFileBase& target, const std::string& section) const override;
};

/** [rad] total turn of the odometry before the rotation scale counts as observed. */
constexpr double kUninformedTurnRad = 0.5;
/** [m] distance travelled before the translation scale counts as observed: a 5 % spread of
 * the scale moves the set by at most 0.1 m, about the scan's resolution. */
constexpr double kUninformedDistanceM = 2.0;
/** Physically plausible range of the translation scale. */
constexpr double kTranslationScaleMin = 0.7, kTranslationScaleMax = 1.3;

class OdometryMotionModel
{
   public:
	explicit OdometryMotionModel(const TOdometryMotionOptions& options) : m_opt(options) {}

	/** Draws the calibration state of a new particle from its prior. Also used after each
	 * resampling until the robot has first turned kUninformedTurnRad in total: before that no
	 * evidence can have told scales apart (a 0.2 spread of the scale moves headings by at
	 * most 6 deg), and resampling would only keep the scales of a few random ancestors. */
	void drawRotationScale(VineyardParticle& p, mrpt::random::CRandomGenerator& rng) const;
	/** The same for the translation scale, until the robot has travelled kUninformedDistanceM. */
	void drawTranslationScale(VineyardParticle& p, mrpt::random::CRandomGenerator& rng) const;

	/** Moves `p` by one odometry increment (in the robot frame of the previous pose; a negative
	 * x is reversing), its heading change corrected by the particle's rotation scale, with
	 * its distance by its translation scale, with noise drawn from `rng`. */
	void propagate(VineyardParticle& p, const mrpt::poses::CPose2D& increment, mrpt::random::CRandomGenerator& rng) const;

	const TOdometryMotionOptions& options() const { return m_opt; }

   private:
	TOdometryMotionOptions m_opt;
};
}  // namespace spf
