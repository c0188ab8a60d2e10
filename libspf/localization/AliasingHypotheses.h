#pragma once
// The hypothesis mechanism. A vineyard is (nearly) symmetric under a shift by one row spacing
// across the rows and by one vine spacing along them, and the two are told apart by different
// evidence:
//
// - Along the rows, the scan itself tells (row ends, posts, gaps), but only for particles that
//   are there. So every step replaces the least likely share of the set by copies of particles
//   (drawn by weight) moved by one vine spacing either way; the particle weights judge them.
//   A copy keeps its source's odometry calibration, and a GPS bias mean shifted by the opposite
//   amount, so that it explains the past fixes as its source does. It claims that its source's
//   past was off by the shift, and pays for the claim: its log-weight is its source's plus the
//   log-ratio of the two bias means under their marginal prior N(0, sigma_b^2 - P)
//   (GpsBiasModel), plus what the source's recent scans say of its past moved by the shift
//   (addShiftEvidence), remembered as long as a bias mean remembers its fixes. No tuned
//   weights: the GPS and scan models price the shift.
// - Across the rows, every corridor looks the same to the scan, and only the GPS over time can
//   tell: a copy one row over explains the fixes of the moment as well as its source (its bias
//   absorbs the shift) and so was too cheap. AcrossRowEvidence therefore keeps, for the
//   estimated track shifted by one row spacing either way, the GPS evidence accumulated through
//   the same Gauss-Markov bias model, and moves the set when a shift is decisively better.

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/random/RandomGenerators.h>

#include <array>
#include <optional>
#include <vector>

#include "libspf/localization/VineyardParticle.h"
#include "libspf/geometry/MapGeometry.h"

namespace spf
{
struct THypothesisOptions : public mrpt::config::CLoadableOptions
{
	/** Share of the particles replaced by copies one vine spacing along the rows each step,
	 * in [0, 0.5]. 0: off. */
	double fraction = 0.05;
	/** Weigh the track one row spacing either way by the GPS evidence, and move the set when a
	 * shift is decisively better (AcrossRowEvidence). */
	bool across_rows = true;
	/** Weigh the track driven the other way by the GPS evidence, and turn the set round when it
	 * is decisively better (ReversedTrackEvidence). */
	bool reversal = true;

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

	/** Replaces the least likely share of `particles` by copies shifted along the rows. `biasMeanVariance`:
	 * the variance of a bias mean under its marginal prior (sigma_b^2 - P; 0: no bias model,
	 * copies keep their source's bias and weight). Returns the number of copies made. */
	std::size_t inject(std::vector<VineyardParticle>& particles, std::vector<double>& logW, double biasMeanVariance,
		mrpt::random::CRandomGenerator& rng);

	/** Whether copies are made (the map has a vine spacing and `fraction` > 0): then every
	 * scan is also scored along the estimated track, whole vine spacings either way, for the
	 * pasts the copies claim (addShiftEvidence). */
	bool makesCopies() const { return !m_shifts.empty() && m_opt.fraction > 0; }
	/** The scan is scored at the estimated track moved by k vine spacings, k = -2..2 (index k + 2). */
	static constexpr int kScoredModes = 5;
	using ModeScores = std::array<double, kScoredModes>;
	using ModeTranslations = std::array<mrpt::math::TPoint2D, kScoredModes>;
	/** Those translations (all zero when the map has no vine spacing). */
	const ModeTranslations& scoredTranslations() const { return m_scoredTranslations; }
	/** Adds one scan's evidence to each particle's memory of its shifted pasts
	 * (VineyardParticle::alongEvidenceOn / Back), first faded by `decay`. A particle is taken
	 * to be on the track's vine nearest to it (its along-row offset from `track`, in vine
	 * spacings, rounded to -1..1): its evidence is the scan one vine on / back from there
	 * minus at it, times the weight its update gave the scan (`scanWeight`, 1 - alpha of eq. 6). */
	void addShiftEvidence(std::vector<VineyardParticle>& particles, const mrpt::math::TPoint2D& track,
		const ModeScores& scores, const std::vector<double>& scanWeight, double decay) const;

   private:
	THypothesisOptions m_opt;
	std::vector<mrpt::math::TPoint2D> m_shifts;	 //!< the shifts a copy may take, both signs
	ModeTranslations m_scoredTranslations{};
	static constexpr int kTrackMode = kScoredModes / 2;	 //!< the index of the track itself
	// scratch, kept to avoid allocation per step
	std::vector<std::size_t> m_order;
	std::vector<double> m_cdf;
	std::vector<char> m_replaced;
};

/** The GPS evidence for the estimated track shifted by one row spacing either way against the
 * track itself: one Kalman filter of the bias per shift (the particles' Gauss-Markov model and
 * their shared covariance), the log-likelihoods of its innovations summed
 * (GpsBiasModel::trackLogLikelihood: the model's Gaussian, bounded at outlier_sigmas).
 * It remembers what the particles forget: a set that drifted or jumped one corridor over keeps
 * explaining each new fix through its bias, but its whole history of fixes does not fit. */
class AcrossRowEvidence
{
   public:
	/** Log Bayes factor beyond which a shift is taken: "strong" evidence (odds 20 : 1) on the
	 * conventional scale, so that near-ties never move the set. */
	static constexpr double kDecisiveLogOdds = 3.0;

	/** Off (never moves the set) without an across-row shift or when options.across_rows is false. */
	AcrossRowEvidence(const THypothesisOptions& options, const AliasingShifts& shifts);
	bool enabled() const { return m_enabled; }
	/** One row spacing across the rows (zero when off). */
	const mrpt::math::TPoint2D& step() const { return m_step; }
	/** Forgets every fix; the track's bias estimate (and so the shifts') restarts at `trackBias`. */
	void reset(const mrpt::math::TPoint2D& trackBias = {0, 0});

	/** A fix at `timeS`: `decay` and `P` (per-axis bias variance before this fix) as the
	 * particles got them. The fix weighs with the GPS model's own likelihood: eq. (6)'s alpha
	 * tempers the GPS against the scan in the particles' weights, and no scan enters here. */
	void scoreFix(double timeS, const mrpt::math::TPoint2D& estimate, const mrpt::math::TPoint2D& fix, double S,
		double decay, double P, double outlierSigmas);

	struct Move
	{
		mrpt::math::TPoint2D shift;	 //!< to add to every particle's position
		mrpt::math::TPoint2D bias;	//!< to add to every particle's bias mean
		/** Since when the track was off [s]: where the shift's log Bayes factor was lowest (the
		 * changepoint of its cumulative sum); -inf if it rose from the first fix on. */
		double since = 0;
	};
	/** The move to make when a shift beats the track by kDecisiveLogOdds; the evidence is then
	 * re-centred on the new track (the old one becomes the shift back). */
	std::optional<Move> decisiveMove();

	/** A scan's log-likelihoods at the track, one row back and one row on (`scores`), weighed
	 * by what the particles' updates gave the scan (`scanWeight`, 1 - alpha of eq. 6), added to
	 * what the earlier scans said, first faded by `decay` (remembered as long as a bias mean
	 * remembers its fixes, as along the rows). Only shiftPosterior() weighs it: the moves are
	 * taken on the fixes, which the evidence remembers for the whole recording. */
	void scoreScan(const std::array<double, 3>& scores, double scanWeight, double decay);

	/** The offset of the true track from the estimated one across the rows, as the evidence
	 * weighs it: no shift, one row back and one row on, weighted by their odds from the fixes
	 * and the recent scans (equal prior odds, as for the moves). Zero when off. */
	struct ShiftPosterior
	{
		mrpt::math::TPoint2D mean{0, 0};  //!< the expected shift
		double varXX = 0, varXY = 0, varYY = 0;	 //!< its covariance
	};
	ShiftPosterior shiftPosterior() const;

	/** Log Bayes factors of the shifts (-1 row, +1 row) against the track. */
	std::pair<double, double> logOdds() const { return {m_logEvidence[1] - m_logEvidence[0], m_logEvidence[2] - m_logEvidence[0]}; }

   private:
	bool m_enabled = false;
	mrpt::math::TPoint2D m_step{0, 0};	//!< one row spacing
	// index 0: the track, 1: one row back (-m_step), 2: one row on (+m_step)
	std::array<mrpt::math::TPoint2D, 3> m_bias;
	std::array<double, 3> m_logEvidence{};
	std::array<double, 3> m_scanLogOdds{};	//!< the recent scans' log Bayes factors against the track (index 0: 0)
	// per shift: the lowest log Bayes factor against the track so far, and when it was reached
	std::array<double, 3> m_lowestOdds{}, m_lowestOddsTime{};
	double m_lastTime = 0;
};
}  // namespace spf
