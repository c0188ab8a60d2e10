#pragma once
// The localiser: MRPT's CMonteCarloLocalization2D on a CSemanticWallMap, initialised from the
// first GPS fix, driven by odometry increments and semantic scans (which carry the GPS fix of
// their instant, so that the map weights GPS and semantics jointly per particle), with
// re-seeding around the GPS when the estimate and the fixes stop agreeing.

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>

#include <deque>
#include <memory>
#include <optional>

#include "libspf/likelihood/SemanticLikelihood.h"
#include "libspf/localization/TLocalizerOptions.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/obs/CObservationSemanticScan.h"

namespace spf
{
struct LocalizerStep
{
	bool initialised = false;  //!< false until the first GPS fix arrived
	mrpt::math::TPose2D pose;  //!< weighted mean, circular mean heading
	mrpt::math::CMatrixDouble33 cov;  //!< weighted covariance (x, y, phi), heading wrapped about the mean
	std::size_t particles = 0;
	double essBeforeResample = 0;  //!< normalised ESS of the updated weights
	LikelihoodBreakdown atEstimate;	 //!< the likelihood terms evaluated at the estimate
	std::optional<double> gpsResidual;	//!< |estimate - fix| [m] when this step had a fix
	std::size_t reseeded = 0;  //!< particles re-seeded around the GPS in this step
	bool headingAligned = false;  //!< this step re-drew the particles from the motion/GPS alignment
	int corridorSwitch = 0;	 //!< +1 / -1: this step moved the set one row spacing (aliasing.corridor_switch)
	double timeFilterMs = 0;  //!< prediction + update + resampling
	double timeLikelihoodMs = 0;  //!< the part of it spent in the map's likelihood
};

class SemanticLocalizer
{
   public:
	SemanticLocalizer(std::shared_ptr<const CSemanticWallMap> map, const TLocalizerOptions& options, std::uint64_t seed);
	~SemanticLocalizer();

	/** One filter step. `odometryIncrement`: the robot's motion since the previous step
	 * (nullopt: no motion information). `scan`: the semantic observation of this instant,
	 * possibly with a GPS fix attached (never null; may have no beams). */
	LocalizerStep step(
		double timeS, const std::optional<mrpt::poses::CPose2D>& odometryIncrement,
		const CObservationSemanticScan::Ptr& scan);

	const mrpt::slam::CMonteCarloLocalization2D& particles() const;

   private:
	void initialiseAround(const mrpt::math::TPoint2D& fix, double sigma, std::size_t count);
	std::size_t maybeReseed(double timeS, const CObservationSemanticScan& scan, const mrpt::math::TPoint2D& fix);
	void computeEstimate(LocalizerStep& out) const;
	void injectCorridorShadows();
	/** Indices of the `n` least likely particles, ascending, and a sampler of the others by
	 * weight: what both the shadows and the recovery replace and copy from. */
	std::vector<std::size_t> leastLikely(std::size_t n) const;
	std::size_t drawByWeightExcept(const std::vector<double>& cdf, const std::vector<std::size_t>& excluded);
	std::vector<double> weightCdf() const;
	/** Accumulates the GPS evidence for the neighbouring corridors; moves the set when it is
	 * strong enough. Returns the direction moved (0: none). */
	int maybeSwitchCorridor(double timeS, const CObservationSemanticScan& scan, const mrpt::math::TPoint2D& fix,
		const mrpt::math::TPose2D& estimate);
	/** Collects odometry/GPS pairs until the robot has moved enough, then weights the
	 * particles by the heading of the odometry track rigidly aligned onto the fixes. */
	void alignHeadingFromMotion(const std::optional<mrpt::poses::CPose2D>& increment,
		const std::optional<mrpt::math::TPoint2D>& fix);

	class CTimedMCL;
	std::shared_ptr<const CSemanticWallMap> m_map;
	TLocalizerOptions m_options;
	std::unique_ptr<CTimedMCL> m_pdf;
	mrpt::bayes::CParticleFilter m_pf;
	mrpt::random::CRandomGenerator m_rng;  //!< our own draws (init, re-seeding)
	bool m_initialised = false;
	struct GpsResidual
	{
		double t;  //!< [s]
		double z2;	//!< |fix - estimate|^2 / sigma^2
		double dx, dy;	//!< fix - estimate [m]
	};
	std::deque<GpsResidual> m_residuals;
	double m_lastReseedS = -1e300;
	std::optional<mrpt::math::TPoint2D> m_corridorShift;  //!< one row spacing across the rows (nullopt: < 2 rows)
	std::optional<mrpt::math::TPoint2D> m_alongShift;  //!< one landmark spacing along the rows
	double m_switchEvidence[2] = {0, 0};  //!< forgotten GPS log-likelihood ratio for -1 / +1 corridor
	std::optional<double> m_switchLastS;  //!< time of the last evidence update
	// heading from motion
	bool m_headingAligned = false;
	mrpt::poses::CPose2D m_odomSinceInit;  //!< odometry integrated since the first fix
	double m_travelSinceInit = 0;
	std::vector<std::pair<mrpt::math::TPoint2D, mrpt::math::TPoint2D>> m_alignPairs;	//!< (odometry, fix)
};
}  // namespace spf
