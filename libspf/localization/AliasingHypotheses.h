#pragma once
// The one hypothesis mechanism. A vineyard is (nearly) symmetric under a shift by one row
// spacing across the rows and by one vine spacing along them: a particle set that locked onto
// the wrong corridor or vine sees the same semantics as in the right one, and only evidence
// accumulated over time (GPS, row ends, gaps, posts) can tell. So that the right hypothesis is
// never lost for lack of particles, every step replaces the least likely share of the set by
// copies of particles (drawn by weight) moved by one of these shifts.
//
// A copy keeps what its source has learnt: its odometry calibration, and a GPS bias mean
// shifted by the opposite amount, so that it explains the past fixes exactly as its source
// does. What it cannot keep for free is the bias's prior: a copy whose bias must be 2.5 m to
// explain the fixes is less likely than its source with a bias near zero. Its log-weight is
// its source's plus the log-ratio of the two bias means under their marginal prior
// N(0, sigma_b^2 - P) (GpsBiasModel). No tuned weights: the GPS model prices the shift.

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/random/RandomGenerators.h>

#include <optional>
#include <vector>

#include "libspf/localization/VineyardParticle.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf
{
struct THypothesisOptions : public mrpt::config::CLoadableOptions
{
	/** Share of the particles replaced by shifted copies each step, in [0, 0.5]. 0: off. */
	double fraction = 0.05;
	bool along_rows = true;	 //!< also shift by one vine spacing along the rows

	void validate() const;
	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void saveToConfigFile(mrpt::config::CConfigFileBase& target, const std::string& section) const override;
};

/** The map's aliasing shifts: one row spacing across, one vine spacing along (nullopt: the
 * map has fewer than two rows of at least two landmarks / no vine spacing). */
struct AliasingShifts
{
	std::optional<mrpt::math::TPoint2D> acrossRows, alongRows;
};
AliasingShifts aliasingShiftsOf(const MapGeometry& map);

class AliasingHypotheses
{
   public:
	AliasingHypotheses(const THypothesisOptions& options, const AliasingShifts& shifts);

	/** Replaces the least likely share of `particles` by shifted copies. `biasMeanVariance`:
	 * the variance of a bias mean under its marginal prior (sigma_b^2 - P; 0: no bias model,
	 * copies keep their source's bias and weight). Returns the number of copies made. */
	std::size_t inject(std::vector<VineyardParticle>& particles, std::vector<double>& logW, double biasMeanVariance,
		mrpt::random::CRandomGenerator& rng);

   private:
	THypothesisOptions m_opt;
	std::vector<mrpt::math::TPoint2D> m_shifts;	 //!< the shifts a copy may take, both signs
	// scratch, kept to avoid allocation per step
	std::vector<std::size_t> m_order;
	std::vector<double> m_cdf;
	std::vector<char> m_replaced;
};
}  // namespace spf
