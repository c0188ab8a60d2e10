#pragma once
// The third symmetry of a vineyard: in a corridor with a row on either side, the scan of a robot
// turned round looks like the scan of the robot itself. A set that settles on the reversed heading
// in its first scans (the GPS has not yet seen the robot move) then drives the odometry the wrong
// way: its track is the true one mirrored through the point where it started, and every
// particle is wrong alike, so no weight tells them apart. Only the fixes do, over time.
//
// So, as AcrossRowEvidence does for the tracks one row over, this keeps the GPS evidence for
// the estimated track driven the other way: the track point-reflected through where it stood
// one GPS-bias correlation time ago (or at the first fix, if that is more recent), scored
// through the same Gauss-Markov bias model against the track itself. Reflected through a recent
// point, the alternative stays close to the track while the robot stands or turns on the spot
// (no evidence either way) and falls far behind it as soon as a right track drives on.

#include <mrpt/math/TPoint2D.h>

#include <deque>
#include <optional>
#include <vector>

namespace spf
{
class ReversedTrackEvidence
{
   public:
	/** Log Bayes factor beyond which the set is turned round, as for the moves across rows. */
	static constexpr double kDecisiveLogOdds = 3.0;

	/** `windowS`: how far back the reflection point lies (the GPS bias's correlation time). */
	ReversedTrackEvidence(bool enabled, double windowS);
	bool enabled() const { return m_enabled; }
	/** Forgets every fix; the track's bias estimate restarts at `trackBias`. */
	void reset(const mrpt::math::TPoint2D& trackBias = {0, 0});

	/** A fix at `timeS`, with the track's estimate at that instant; the other arguments as
	 * AcrossRowEvidence::scoreFix takes them. */
	void scoreFix(double timeS, const mrpt::math::TPoint2D& estimate, const mrpt::math::TPoint2D& fix, double S,
		double decay, double P, double outlierSigmas);

	/** Log Bayes factor of the reversed track against the track, over the window. */
	double logOdds() const { return m_logOdds; }

	/** A fix of the window as the turned track saw it, for the evidence about that track's
	 * neighbours (AcrossRowEvidence) to start from. */
	struct TurnedFix
	{
		double t;
		mrpt::math::TPoint2D estimate, fix;
		double S, decay, P;
	};
	struct Reversal
	{
		mrpt::math::TPoint2D centre;  //!< every particle's position p becomes 2 centre - p, its heading + pi
		mrpt::math::TPoint2D bias;	//!< to add to every particle's bias mean
		double since = 0;  //!< when the track stood at `centre` [s]: the past from then on is reflected too
		mrpt::math::TPoint2D biasSince;	 //!< the track's bias estimate then (the turned track's too)
		std::vector<TurnedFix> fixes;  //!< the window's fixes, oldest first
	};
	/** The reversal to make when the reversed track beats the track by kDecisiveLogOdds; the
	 * evidence then restarts from the turned track. */
	std::optional<Reversal> decisiveReversal();

   private:
	struct Fix
	{
		double t;
		mrpt::math::TPoint2D estimate, fix;
		double S, decay, P;
		mrpt::math::TPoint2D trackBiasBefore;  //!< the track's bias estimate entering this fix, decayed
		double trackLogLikelihood;
	};
	bool m_enabled;
	double m_windowS;
	mrpt::math::TPoint2D m_trackBias{0, 0};
	std::deque<Fix> m_window;
	double m_logOdds = 0;
	mrpt::math::TPoint2D m_reversedBias{0, 0};	//!< the reversed track's bias estimate after the last fix
};
}  // namespace spf
