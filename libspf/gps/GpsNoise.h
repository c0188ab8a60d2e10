#pragma once
// Seeded degradation of a centimetre-grade (RTK) GPS track into the fixes a consumer receiver
// would give, so that the localiser can be tested against realistic GPS:
//   none      - the fix unchanged;
//   iid:CEP   - i.i.d. Gaussian per axis with the given circular error probable
//               (sigma = CEP / 1.1774, since CEP = sigma * sqrt(2 ln 2));
//   gm        - white Gaussian noise + a first-order Gauss-Markov bias (a slowly wandering
//               offset, as multipath / atmosphere give) + rare heavy-tailed Student-t outliers.
// Models work on timestamps, not on frame counts, so the bias decorrelates in seconds whatever
// the fix rate or gaps in the data. Offsets are horizontal, in local ENU metres.

#include <cstdint>
#include <random>
#include <string>

namespace spf
{
struct GpsNoiseParams
{
	enum class Kind
	{
		None,
		Iid,
		GaussMarkov
	};
	Kind kind = Kind::None;

	/** iid: 1-sigma per axis [m]. */
	double iidSigma = 0;

	/** gm: white noise, 1-sigma per axis [m]. */
	double whiteSigma = 1.0;
	/** gm: stationary 1-sigma per axis of the Gauss-Markov bias [m]. */
	double biasSigma = 1.0;
	/** gm: correlation time of the bias [s] (autocorrelation exp(-lag/tau)). */
	double biasTau = 30.0;
	/** gm: probability that a fix is an outlier. */
	double outlierRate = 0.005;
	/** gm: degrees of freedom of the Student-t outlier (per axis). */
	double outlierDof = 3.0;
	/** gm: scale of the Student-t outlier [m]. */
	double outlierScale = 4.0;

	/** The 1-sigma per horizontal axis [m] the degraded fix states, as a receiver would report
	 * it. Negative = the model's own: none -> noneStatedSigma, iid -> iidSigma,
	 * gm -> sqrt(white^2 + bias^2) (a receiver does not know about its outliers). */
	double statedSigma = -1;
	/** The accuracy stated for undegraded (RTK) fixes [m]. */
	double noneStatedSigma = 0.05;

	/** The stated 1-sigma per axis that fixes of this model carry. */
	double effectiveStatedSigma() const;
	/** A short, parseable description, e.g. "gm:white=1,bias=1,tau=30,...". */
	std::string describe() const;
};

/** Parses `none`, `iid:CEP_M` or `gm` (optionally `gm:key=value,...` with keys white, bias,
 * tau, outlier_rate, outlier_dof, outlier_scale) and, for any model, `,stated=S`.
 * Throws spf::Error on unknown models, bad numbers or out-of-range values. */
GpsNoiseParams parseGpsNoiseSpec(const std::string& spec);

/** Throws spf::Error if a parameter is out of its valid range. */
void validate(const GpsNoiseParams& p);

/** One degraded fix: the horizontal offset to add to the true position, and its parts. */
struct GpsNoiseSample
{
	double east = 0, north = 0;	 //!< total offset [m]
	double biasEast = 0, biasNorth = 0;	 //!< gm: the Gauss-Markov part [m]
	bool outlier = false;  //!< gm: a Student-t outlier was added
	double statedSigma = 0;	 //!< 1-sigma per axis the fix should carry [m]
};

/** A stateful noise generator for one track. Deterministic for (params, seed, timestamps). */
class GpsNoiseModel
{
   public:
	GpsNoiseModel(const GpsNoiseParams& params, std::uint64_t seed);

	/** The noise of the fix at time t [s]. Times must not decrease (throws spf::Error);
	 * the Gauss-Markov bias is propagated exactly over any dt: phi = exp(-dt/tau),
	 * b <- phi b + sigma sqrt(1 - phi^2) w, starting from its stationary distribution. */
	GpsNoiseSample sample(double t);

	const GpsNoiseParams& params() const { return m_params; }

   private:
	double normal() { return m_normal(m_rng); }

	GpsNoiseParams m_params;
	std::mt19937_64 m_rng;
	std::normal_distribution<double> m_normal{0.0, 1.0};
	std::uniform_real_distribution<double> m_uniform{0.0, 1.0};
	std::student_t_distribution<double> m_studentT;
	bool m_started = false;
	double m_lastT = 0;
	double m_biasE = 0, m_biasN = 0;
};
}  // namespace spf
