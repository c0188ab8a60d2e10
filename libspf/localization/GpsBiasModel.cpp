#include "libspf/localization/GpsBiasModel.h"

#include <mrpt/config/CConfigFileBase.h>

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"

namespace spf
{
void TGpsErrorOptions::validate() const
{
	const OptionCheck require("gps");
	require(std::isfinite(white_sigma) && white_sigma < 1000, "white_sigma must be a number below 1000 m");
	require(bias_sigma, NumericRange::rightOpen(0, 1000), "bias_sigma must be in [0, 1000) m");
	require(bias_tau_s, NumericRange::open(0, 1e6), "bias_tau_s must be in (0, 1e6) s");
	require(outlier_sigmas, NumericRange::above(1), "outlier_sigmas must be > 1");
	require(uere_m, NumericRange::open(0, 1000), "uere_m must be in (0, 1000) m");
}

void TGpsErrorOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section)
{
	white_sigma = readNumber(source, section, "white_sigma", white_sigma);
	bias_sigma = readNumber(source, section, "bias_sigma", bias_sigma);
	bias_tau_s = readNumber(source, section, "bias_tau_s", bias_tau_s);
	outlier_sigmas = readNumber(source, section, "outlier_sigmas", outlier_sigmas);
	uere_m = readNumber(source, section, "uere_m", uere_m);
	validate();
}

void TGpsErrorOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(white_sigma, "[m] white noise per axis; <= 0: from the stated sigma");
	MRPT_SAVE_CONFIG_VAR_COMMENT(bias_sigma, "[m] Gauss-Markov bias std. dev. per axis");
	MRPT_SAVE_CONFIG_VAR_COMMENT(bias_tau_s, "[s] bias correlation time");
	MRPT_SAVE_CONFIG_VAR_COMMENT(outlier_sigmas, "innovations beyond this many sigmas are outliers");
	MRPT_SAVE_CONFIG_VAR_COMMENT(uere_m, "[m] sigma = HDOP x this for fixes without a stated sigma");
}

GpsBiasModel::GpsBiasModel(const TGpsErrorOptions& options) : m_opt(options)
{
	m_opt.validate();
	reset();
}

void GpsBiasModel::reset()
{
	m_P = m_opt.bias_sigma * m_opt.bias_sigma;
	m_lastS.reset();
}

double GpsBiasModel::predict(double timeS)
{
	// |dt|: the process is time-reversible, and a stamp that steps back must not make a exceed 1.
	const double dt = m_lastS ? std::abs(timeS - *m_lastS) : 0.0;
	m_lastS = timeS;
	const double a = std::exp(-dt / m_opt.bias_tau_s);
	const double q = m_opt.bias_sigma * m_opt.bias_sigma;
	m_P = a * a * m_P + q * (1 - a * a);
	return a;
}

double GpsBiasModel::innovationVariance(double statedSigma) const
{
	double white2 = m_opt.white_sigma * m_opt.white_sigma;
	if (m_opt.white_sigma <= 0)
	{
		// The stated sigma is the receiver's total error; what the bias does not explain is white.
		const double b2 = m_opt.bias_sigma * m_opt.bias_sigma;
		white2 = std::max(statedSigma * statedSigma - b2, 0.25 * statedSigma * statedSigma);
	}
	return m_P + white2;
}
}  // namespace spf
