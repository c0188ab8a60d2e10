#include "libspf/localization/OdometryMotionModel.h"

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/bits_math.h>

#include <algorithm>
#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"

namespace spf
{
void TOdometryMotionOptions::validate() const
{
	const OptionCheck require("motion");
	require(translation_sigma_per_m, NumericRange::rightOpen(0, 1), "translation_sigma_per_m must be in [0, 1)");
	require(lateral_sigma_per_m, NumericRange::rightOpen(0, 1), "lateral_sigma_per_m must be in [0, 1)");
	require(translation_sigma_min, NumericRange::open(0, 1), "translation_sigma_min must be in (0, 1) m");
	require(rotation_sigma_per_rad, NumericRange::rightOpen(0, 1), "rotation_sigma_per_rad must be in [0, 1)");
	require(rotation_sigma_per_sqrt_m_deg, NumericRange::rightOpen(0, 45),
		"rotation_sigma_per_sqrt_m_deg must be in [0, 45)");
	require(rotation_sigma_min_deg, NumericRange::open(0, 45), "rotation_sigma_min_deg must be in (0, 45)");
	require(std::isfinite(rotation_scale_min) && std::isfinite(rotation_scale_max) && rotation_scale_min > 0 &&
				rotation_scale_min <= rotation_scale_max && rotation_scale_max <= 10,
		"need 0 < rotation_scale_min <= rotation_scale_max <= 10");
	require(rotation_scale_prior, NumericRange::closed(rotation_scale_min, rotation_scale_max),
		"rotation_scale_prior must lie in [rotation_scale_min, rotation_scale_max]");
	require(rotation_scale_prior_sigma, NumericRange::closed(0, 1), "rotation_scale_prior_sigma must be in [0, 1]");
	require(rotation_scale_walk, NumericRange::closed(0, 1), "rotation_scale_walk must be in [0, 1]");
	require(translation_scale_prior_sigma, NumericRange::closed(0, 0.2),
		"translation_scale_prior_sigma must be in [0, 0.2]");
	require(translation_scale_walk, NumericRange::closed(0, 0.1), "translation_scale_walk must be in [0, 0.1]");
}

void TOdometryMotionOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section)
{
	translation_sigma_per_m = readNumber(source, section, "translation_sigma_per_m", translation_sigma_per_m);
	lateral_sigma_per_m = readNumber(source, section, "lateral_sigma_per_m", lateral_sigma_per_m);
	translation_sigma_min = readNumber(source, section, "translation_sigma_min", translation_sigma_min);
	rotation_sigma_per_rad = readNumber(source, section, "rotation_sigma_per_rad", rotation_sigma_per_rad);
	rotation_sigma_per_sqrt_m_deg = readNumber(source, section, "rotation_sigma_per_sqrt_m_deg", rotation_sigma_per_sqrt_m_deg);
	rotation_sigma_min_deg = readNumber(source, section, "rotation_sigma_min_deg", rotation_sigma_min_deg);
	rotation_scale_prior = readNumber(source, section, "rotation_scale_prior", rotation_scale_prior);
	rotation_scale_prior_sigma = readNumber(source, section, "rotation_scale_prior_sigma", rotation_scale_prior_sigma);
	rotation_scale_walk = readNumber(source, section, "rotation_scale_walk", rotation_scale_walk);
	rotation_scale_min = readNumber(source, section, "rotation_scale_min", rotation_scale_min);
	rotation_scale_max = readNumber(source, section, "rotation_scale_max", rotation_scale_max);
	translation_scale_prior_sigma =
		readNumber(source, section, "translation_scale_prior_sigma", translation_scale_prior_sigma);
	translation_scale_walk = readNumber(source, section, "translation_scale_walk", translation_scale_walk);
	validate();
}

void TOdometryMotionOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(translation_sigma_per_m, "std. dev. of the distance, fraction of it");
	MRPT_SAVE_CONFIG_VAR_COMMENT(lateral_sigma_per_m, "std. dev. of sideways slip, fraction of the distance");
	MRPT_SAVE_CONFIG_VAR_COMMENT(translation_sigma_min, "[m] per step");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_sigma_per_rad, "std. dev. of the heading change, fraction of it");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_sigma_per_sqrt_m_deg, "[deg] heading random walk per sqrt(m)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_sigma_min_deg, "[deg] per step");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_scale_prior, "prior mean of true/odometry heading change");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_scale_prior_sigma, "its prior std. dev.");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_scale_walk, "random walk of the scale per sqrt(rad turned)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_scale_min, "lower bound of the scale");
	MRPT_SAVE_CONFIG_VAR_COMMENT(rotation_scale_max, "upper bound of the scale");
	MRPT_SAVE_CONFIG_VAR_COMMENT(translation_scale_prior_sigma, "prior std. dev. of true/odometry distance");
	MRPT_SAVE_CONFIG_VAR_COMMENT(translation_scale_walk, "random walk of that scale per sqrt(m)");
}

void OdometryMotionModel::drawRotationScale(VineyardParticle& p, mrpt::random::CRandomGenerator& rng) const
{
	p.rotationScale = std::clamp(rng.drawGaussian1D(m_opt.rotation_scale_prior, m_opt.rotation_scale_prior_sigma),
		m_opt.rotation_scale_min, m_opt.rotation_scale_max);
}

void OdometryMotionModel::drawTranslationScale(VineyardParticle& p, mrpt::random::CRandomGenerator& rng) const
{
	p.translationScale = m_opt.translation_scale_prior_sigma > 0
		? std::clamp(rng.drawGaussian1D(1.0, m_opt.translation_scale_prior_sigma), kTranslationScaleMin, kTranslationScaleMax)
		: 1.0;
}

void OdometryMotionModel::propagate(
	VineyardParticle& p, const mrpt::poses::CPose2D& increment, mrpt::random::CRandomGenerator& rng) const
{
	const double dx = p.translationScale * increment.x(), dy = p.translationScale * increment.y();
	const double dist = std::hypot(dx, dy);
	const double turned = std::abs(increment.phi());
	const double sigmaAlong = std::max(m_opt.translation_sigma_min, m_opt.translation_sigma_per_m * dist);
	const double sigmaSide = std::max(m_opt.translation_sigma_min, m_opt.lateral_sigma_per_m * dist);
	const double sigmaRot = std::max(mrpt::DEG2RAD(m_opt.rotation_sigma_min_deg),
		std::hypot(m_opt.rotation_sigma_per_rad * p.rotationScale * turned,
			mrpt::DEG2RAD(m_opt.rotation_sigma_per_sqrt_m_deg) * std::sqrt(dist)));

	const double dphi = p.rotationScale * increment.phi() + rng.drawGaussian1D(0, sigmaRot);
	// Along and across the direction of the increment (reversing keeps its sign in dx).
	const double ux = dist > 1e-9 ? dx / dist : 1.0, uy = dist > 1e-9 ? dy / dist : 0.0;
	const double along = rng.drawGaussian1D(0, sigmaAlong), side = rng.drawGaussian1D(0, sigmaSide);
	const double mx = dx + ux * along - uy * side, my = dy + uy * along + ux * side;
	// The translation happened while turning: apply it at the mid-increment heading.
	const double h = p.phi + 0.5 * (dphi - increment.phi());
	const double c = std::cos(h), s = std::sin(h);
	p.x += c * mx - s * my;
	p.y += s * mx + c * my;
	p.phi = std::atan2(std::sin(p.phi + dphi), std::cos(p.phi + dphi));
	// The scale is skid-steer slip in turns: it can only change (and only be observed) while
	// turning. A walk per metre would let it drift unobserved along every straight row.
	if (m_opt.rotation_scale_walk > 0 && turned > 0)
		p.rotationScale = std::clamp(p.rotationScale + rng.drawGaussian1D(0, m_opt.rotation_scale_walk * std::sqrt(turned)),
			m_opt.rotation_scale_min, m_opt.rotation_scale_max);
	if (m_opt.translation_scale_prior_sigma > 0 && m_opt.translation_scale_walk > 0 && dist > 0)
		p.translationScale = std::clamp(p.translationScale + rng.drawGaussian1D(0, m_opt.translation_scale_walk * std::sqrt(dist)),
			kTranslationScaleMin, kTranslationScaleMax);
}
}  // namespace spf
