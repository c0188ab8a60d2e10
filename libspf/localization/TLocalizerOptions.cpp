#include "libspf/localization/TLocalizerOptions.h"

#include <mrpt/core/bits_math.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"

namespace spf
{
namespace
{
// Applies `setters[key](node)` for every key of `section`, rejecting unknown keys, so
// that a typo in a config is an error instead of a silently ignored parameter.
void applySection(
	const YAML::Node& root, const std::string& name, const std::string& where,
	const std::map<std::string, std::function<void(const YAML::Node&)>>& setters)
{
	const YAML::Node section = root[name];
	if (!section) return;
	if (!section.IsMap()) throw Error(where + ": section '" + name + "' must be a mapping");
	for (const auto& kv : section)
	{
		const auto key = kv.first.as<std::string>();
		const auto it = setters.find(key);
		if (it == setters.end()) throw Error(where + ": unknown key '" + name + "." + key + "'");
		try
		{
			it->second(kv.second);
		}
		catch (const YAML::Exception& e)
		{
			throw Error(where + ": bad value for '" + name + "." + key + "': " + e.what());
		}
		catch (const Error& e)
		{
			throw Error(where + ": " + name + "." + key + e.what());
		}
	}
}

// A number read with its stated range (NaN and inf are outside every range); the error
// message is completed with the key by applySection.
template <typename T>
T inRange(const YAML::Node& n, const NumericRange& r)
{
	// Read as a double first: "-1" read as unsigned wraps, "1e8" is no integer for yaml-cpp.
	const double v = n.as<double>();
	checkRange(v, r, "");
	if constexpr (std::is_integral_v<T>)
		if (v != static_cast<double>(static_cast<long long>(v))) throw Error(": " + n.Scalar() + " is not an integer");
	return static_cast<T>(v);
}

template <typename T>
std::function<void(const YAML::Node&)> set(T& target)
{
	static_assert(!std::is_arithmetic_v<T> || std::is_same_v<T, bool>, "numbers need a range");
	return [&target](const YAML::Node& n) { target = n.as<T>(); };
}

template <typename T>
std::function<void(const YAML::Node&)> set(T& target, const NumericRange& r)
{
	return [&target, r](const YAML::Node& n) { target = inRange<T>(n, r); };
}

std::function<void(const YAML::Node&)> setDeg(double& targetRad, const NumericRange& r)
{
	return [&targetRad, r](const YAML::Node& n) { targetRad = mrpt::DEG2RAD(inRange<double>(n, r)); };
}
}  // namespace

TLocalizerOptions::TLocalizerOptions()
{
	pf.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
	// KLD sampling redraws the set at every prediction; multinomial is what MRPT's KLD needs.
	pf.resamplingMethod = mrpt::bayes::CParticleFilter::prMultinomial;
	pf.adaptiveSampleSize = true;
	pf.BETA = 0.5;
	kld.KLD_minSampleSize = 80;	 // the paper: 80-500 particles
	kld.KLD_maxSampleSize = 500;
	kld.KLD_binSize_XY = 0.2;
	kld.KLD_binSize_PHI = mrpt::DEG2RAD(5.0);
	kld.KLD_delta = 0.02;
	kld.KLD_epsilon = 0.02;
	motion.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
	motion.gaussianModel = {0.05, mrpt::RAD2DEG(0.001), mrpt::DEG2RAD(2.0), 0.05, 0.02, mrpt::DEG2RAD(0.5)};
}

void TLocalizerOptions::loadFromYaml(const YAML::Node& root, const std::string& where)
{
	// The stated ranges of the numeric options (docs/localization.md lists them).
	const auto kParticles = NumericRange::closed(1, 1e6);
	const auto kShare = NumericRange::closed(0, 1);
	const auto kHalf = NumericRange::closed(0, 0.5);
	const auto kPositive = NumericRange::leftOpen(0, 1e9);
	const auto kDuration = NumericRange::leftOpen(0, 1e6);	// [s]
	const auto kNoise = NumericRange::closed(0, 100);  // motion-model noise coefficients
	const auto kLogWeight = NumericRange::closed(-1e3, 0);
	using mrpt::bayes::CParticleFilter;
	applySection(
		root, "filter", where,
		{{"adaptive_sample_size", set(adaptiveSampleSize)},
		 {"particles_min", set(kld.KLD_minSampleSize, kParticles)},
		 {"particles_max", set(kld.KLD_maxSampleSize, kParticles)},
		 {"particles_fixed", set(fixedSampleSize, kParticles)},
		 {"kld_bin_xy", set(kld.KLD_binSize_XY, NumericRange::leftOpen(0, 100))},
		 {"kld_bin_phi_deg", setDeg(kld.KLD_binSize_PHI, NumericRange::leftOpen(0, 180))},
		 {"kld_delta", set(kld.KLD_delta, NumericRange::open(0, 1))},
		 {"kld_epsilon", set(kld.KLD_epsilon, NumericRange::open(0, 1))},
		 {"kld_min_samples_per_bin", set(kld.KLD_minSamplesPerBin, NumericRange::closed(0, 1e6))},
		 {"algorithm",
		  [&](const YAML::Node& n) {
			  const auto s = n.as<std::string>();
			  if (s == "pfStandardProposal") pf.PF_algorithm = CParticleFilter::pfStandardProposal;
			  else if (s == "pfAuxiliaryPFStandard") pf.PF_algorithm = CParticleFilter::pfAuxiliaryPFStandard;
			  else if (s == "pfAuxiliaryPFOptimal") pf.PF_algorithm = CParticleFilter::pfAuxiliaryPFOptimal;
			  else throw Error(where + ": unknown filter.algorithm '" + s + "'");
		  }},
		 {"resampling",
		  [&](const YAML::Node& n) {
			  const auto s = n.as<std::string>();
			  if (s == "prMultinomial") pf.resamplingMethod = CParticleFilter::prMultinomial;
			  else if (s == "prResidual") pf.resamplingMethod = CParticleFilter::prResidual;
			  else if (s == "prStratified") pf.resamplingMethod = CParticleFilter::prStratified;
			  else if (s == "prSystematic") pf.resamplingMethod = CParticleFilter::prSystematic;
			  else throw Error(where + ": unknown filter.resampling '" + s + "'");
		  }},
		 {"beta", set(pf.BETA, kShare)},
		 {"pow_factor", set(pf.powFactor, NumericRange::leftOpen(0, 1))},
		 {"max_loglikelihood_dyn_range", set(pf.max_loglikelihood_dyn_range, kPositive)}});

	auto& g = motion.gaussianModel;
	applySection(
		root, "motion", where,
		{{"a1", set(g.a1, kNoise)},
		 {"a2", set(g.a2, kNoise)},
		 {"a3", set(g.a3, kNoise)},
		 {"a4", set(g.a4, kNoise)},
		 {"min_std_xy", set(g.minStdXY, NumericRange::closed(0, 100))},
		 {"min_std_phi_deg", setDeg(g.minStdPHI, NumericRange::closed(0, 180))},
		 {"odometry_scale", set(odometryScale, NumericRange::open(0.5, 2))}});

	applySection(
		root, "init", where,
		{{"particles", set(initParticles, kParticles)},
		 {"sigma_scale", set(initSigmaScale, NumericRange::leftOpen(0, 100))},
		 {"gps_uere_m", set(gpsUereIfNoSigma, NumericRange::leftOpen(0, 1000))},
		 {"heading_align_travel_m", set(headingAlignTravelM, NumericRange::closed(-1e6, 1e6))},
		 {"heading_align_sigma_deg", set(headingAlignSigmaDeg, NumericRange::leftOpen(0, 180))},
		 {"landmarks_after_heading", set(landmarksAfterHeading)}});

	applySection(
		root, "aliasing", where,
		{{"fraction", set(aliasingFraction, kHalf)},
		 {"max_corridors", set(aliasingMaxCorridors, NumericRange::closed(1, 100))},
		 {"along_rows", set(aliasingAlong)},
		 {"log_weight", set(aliasingLogWeight, kLogWeight)},
		 {"along_log_weight", set(aliasingAlongLogWeight, kLogWeight)},
		 {"across_rows", set(aliasingAcross)},
		 {"corridor_switch", set(corridorSwitch)},
		 {"switch_memory_s", set(corridorSwitchMemoryS, kDuration)},
		 {"switch_threshold", set(corridorSwitchThreshold, kPositive)},
		 {"switch_semantic_margin", set(corridorSwitchSemanticMargin, NumericRange::closed(0, 1e6))}});

	applySection(
		root, "recovery", where,
		{{"enabled", set(recoveryEnabled)},
		 {"window_s", set(recoveryWindowS, kDuration)},
		 {"threshold", set(recoveryThreshold, kPositive)},
		 {"fraction", set(recoveryFraction, kHalf)},
		 {"corridor_share", set(recoveryCorridorShare, kShare)},
		 {"median", set(recoveryMedian)},
		 {"cooldown_s", set(recoveryCooldownS, NumericRange::closed(0, 1e6))},
		 {"heading_sigma_deg", set(recoveryHeadingSigmaDeg, NumericRange::closed(0, 180))},
		 {"reverse_fraction", set(recoveryReverseFraction, kShare)}});

	if (kld.KLD_minSampleSize < 1 || kld.KLD_maxSampleSize < kld.KLD_minSampleSize)
		throw Error(where + ": filter.particles_min must be >= 1 and <= filter.particles_max");
	if (!(odometryScale > 0.5 && odometryScale < 2.0)) throw Error(where + ": motion.odometry_scale must be in (0.5, 2)");
	if (initParticles < 1) throw Error(where + ": init.particles must be >= 1");
	if (aliasingFraction < 0 || aliasingFraction > 0.5) throw Error(where + ": aliasing.fraction must be in [0, 0.5]");
	if (!(corridorSwitchMemoryS > 0)) throw Error(where + ": aliasing.switch_memory_s must be > 0");
	if (!(corridorSwitchThreshold > 0)) throw Error(where + ": aliasing.switch_threshold must be > 0");
	if (!(corridorSwitchSemanticMargin >= 0)) throw Error(where + ": aliasing.switch_semantic_margin must be >= 0");
	if (!aliasingAcross && !aliasingAlong && aliasingFraction > 0)
		throw Error(where + ": aliasing: across_rows and along_rows both false (set fraction: 0 instead)");
	if (aliasingMaxCorridors < 1) throw Error(where + ": aliasing.max_corridors must be >= 1");
	if (recoveryFraction < 0 || recoveryFraction > 0.5) throw Error(where + ": recovery.fraction must be in [0, 0.5]");
	if (recoveryCorridorShare < 0 || recoveryCorridorShare > 1)
		throw Error(where + ": recovery.corridor_share must be in [0, 1]");
	if (recoveryReverseFraction < 0 || recoveryReverseFraction > 1)
		throw Error(where + ": recovery.reverse_fraction must be in [0, 1]");
}
}  // namespace spf
