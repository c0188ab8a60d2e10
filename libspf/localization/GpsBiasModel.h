#pragma once
// The GPS error as it is: white noise plus a slowly varying bias (a first-order Gauss-Markov
// process per axis, paper 2's model), so that successive fixes are not independent evidence.
// Rao-Blackwellised over the particles: given a particle's track the bias is linear-Gaussian,
// so each particle keeps the bias mean (VineyardParticle::biasX/Y) and this model keeps the
// covariance, which does not depend on the track and is therefore the same for every particle.

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "libspf/localization/VineyardParticle.h"

namespace spf
{
struct TGpsErrorOptions : public mrpt::config::CLoadableOptions
{
	/** [m] std. dev. of the white part, per axis. <= 0: from the fix's stated sigma,
	 * sqrt(stated^2 - bias_sigma^2) (a receiver states its total error). */
	double white_sigma = 0;
	double bias_sigma = 1.0;  //!< [m] stationary std. dev. of the bias, per axis
	double bias_tau_s = 30.0;  //!< [s] correlation time of the bias
	/** A fix whose innovation is beyond this many std. devs. for (almost) the whole set is an
	 * outlier (multipath): it neither weights the particles nor moves the bias. */
	double outlier_sigmas = 4.0;
	/** [m] sigma = HDOP x this, for fixes that state no sigma of their own. */
	double uere_m = 2.0;
	/** The sigma [m] a fix is used with: its stated one, or HDOP x uere_m. */
	double fixSigma(double statedSigma) const { return statedSigma > 0 ? statedSigma : uere_m; }

	void validate() const;
	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void saveToConfigFile(mrpt::config::CConfigFileBase& target, const std::string& section) const override;
};

class GpsBiasModel
{
   public:
	explicit GpsBiasModel(const TGpsErrorOptions& options);

	/** Starts the bias at its stationary distribution (zero mean) for every particle. */
	void reset();

	/** Prepares the update with a fix taken at `timeS`: propagates the shared covariance
	 * (and returns the factor every particle's bias mean decays by). */
	double predict(double timeS);

	/** The per-axis innovation variance S of the current fix with stated sigma `statedSigma`. */
	double innovationVariance(double statedSigma) const;

	/** log N(fix; p + bias, S) up to a constant shared by all particles, for a particle whose
	 * bias mean was already decayed by predict()'s factor. */
	static double logLikelihood(const VineyardParticle& p, const mrpt::math::TPoint2D& fix, double S)
	{
		const double rx = fix.x - p.x - p.biasX, ry = fix.y - p.y - p.biasY;
		return -0.5 * (rx * rx + ry * ry) / S;
	}

	/** The weight of a fix with squared normalised innovation z2 = |r|^2 / S: a Student-t with
	 * 4 degrees of freedom (the Gaussian's -z2/2 near zero; logarithmic in the tails, so
	 * multipath outliers cannot drag the set, yet a set far off is still pulled back). */
	static double robustLogLikelihood(double z2)
	{
		constexpr double nu = 4;
		return -0.5 * (nu + 2) * std::log1p(z2 / nu);
	}

	/** The weight of a fix when tracks a row apart are compared on the fixes (AcrossRowEvidence):
	 * the model's own Gaussian, -z2/2, up to `outlierSigmas`; a fix beyond says no more, as it
	 * does not move a bias either. The Student-t above is for the particles' weights, where its
	 * tails keep pulling a set that is far off; between tracks a row apart its sharper core and
	 * flatter tails discount the fixes that tell them apart. (ReversedTrackEvidence, whose
	 * tracks are metres apart, keeps the Student-t: docs/localization.md.) */
	static double trackLogLikelihood(double z2, double outlierSigmas)
	{
		return -0.5 * std::min(z2, outlierSigmas * outlierSigmas);
	}

	/** Kalman update of a particle's bias mean with the fix (after the weights used it). */
	void updateMean(VineyardParticle& p, const mrpt::math::TPoint2D& fix, double S) const
	{
		const double K = m_P / S;
		p.biasX += K * (fix.x - p.x - p.biasX);
		p.biasY += K * (fix.y - p.y - p.biasY);
	}
	/** Kalman update of the shared covariance, once per fix used. */
	void updateCovariance(double S) { m_P -= m_P * m_P / S; }

	double biasVariance() const { return m_P; }
	const TGpsErrorOptions& options() const { return m_opt; }

   private:
	TGpsErrorOptions m_opt;
	double m_P = 0;	 //!< per-axis variance of the bias given the past fixes (all particles)
	std::optional<double> m_lastS;	//!< time of the last predict()
};
}  // namespace spf
