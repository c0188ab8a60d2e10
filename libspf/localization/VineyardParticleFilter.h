#pragma once
// The particle filter: particles carry pose, odometry rotation scale and GPS bias mean
// (VineyardParticle); prediction by the odometry motion model, weighting by the map's
// semantic likelihood times the bias-aware GPS likelihood, systematic resampling when the
// effective sample size falls. Every draw comes from the random engine passed in.

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/random/RandomGenerators.h>

#include <memory>
#include <optional>
#include <vector>

#include "libspf/likelihood/SemanticLikelihood.h"
#include "libspf/localization/AliasingHypotheses.h"
#include "libspf/localization/GpsBiasModel.h"
#include "libspf/localization/OdometryMotionModel.h"
#include "libspf/localization/ParticleGenealogy.h"
#include "libspf/localization/ReversedTrackEvidence.h"
#include "libspf/localization/VineyardParticle.h"

namespace spf
{
class CSemanticWallMap;

struct TVineyardFilterOptions : public mrpt::config::CLoadableOptions
{
	std::size_t particles = 500;  //!< sample size after the first resampling
	std::size_t init_particles = 2000;	//!< drawn around the first fix (heading unknown)
	double init_sigma_scale = 2.0;	//!< initial position spread = this x the first fix's sigma
	double resample_ess = 0.5;	//!< resample when the normalised ESS falls below this
	/** Scans are scored only once the robot has moved this far [m] or turned this much [deg]
	 * since the last scored scan (amcl's update_min_d / update_min_a): scans of a standing
	 * robot repeat the same evidence, and counting them as independent collapses the set.
	 * GPS fixes are scored at every frame: their correlation is in the bias model. */
	double update_min_d = 0.2, update_min_a_deg = 10;

	void validate() const;
	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void saveToConfigFile(mrpt::config::CConfigFileBase& target, const std::string& section) const override;
};

/** A GPS fix in the map frame with the sigma [m] it is used with. */
struct LocalFix
{
	mrpt::math::TPoint2D position;
	double sigma = 1;
};

/** What the hypothesis step did to the whole set, if anything. */
enum class WholeSetMove
{
	None,
	AcrossRows,	 //!< moved one row over (AcrossRowEvidence)
	TurnedRound	 //!< turned round (ReversedTrackEvidence)
};

struct FilterEstimate
{
	mrpt::math::TPose2D pose;  //!< weighted mean, circular mean heading
	mrpt::math::CMatrixDouble33 cov;  //!< weighted covariance (x, y, phi), heading wrapped about the mean
	double rotationScale = 1, rotationScaleStd = 0;
	double translationScale = 1, translationScaleStd = 0;
	mrpt::math::TPoint2D gpsBias;  //!< weighted mean of the bias means
	std::size_t particles = 0;
};

class VineyardParticleFilter
{
   public:
	VineyardParticleFilter(std::shared_ptr<const CSemanticWallMap> map, const TVineyardFilterOptions& filter,
		const TOdometryMotionOptions& motion, const TGpsErrorOptions& gps, const THypothesisOptions& hypotheses);

	bool initialised() const { return !m_particles.empty(); }
	/** Position from the fix, heading uniform, calibration from its prior. */
	void initialise(const LocalFix& fix, mrpt::random::CRandomGenerator& rng);

	void predict(const mrpt::poses::CPose2D& odometryIncrement, mrpt::random::CRandomGenerator& rng);

	struct UpdateStats
	{
		double ess = 1;	 //!< normalised ESS of the updated weights
		bool gpsUsed = false, gpsOutlier = false;
		double likelihoodMs = 0;
	};
	/** Weights the particles by eq. (6) of the paper, (1 - alpha) log p_obs + alpha log p_gps,
	 * with the map's likelihood options, where p_gps is the bias-aware GPS likelihood of the
	 * fix of this instant (if any; without one: log p_obs alone). The scan must carry no GPS
	 * fix: the map's own GPS term (the stock app's) would count it twice. */
	UpdateStats update(
		double timeS, const CObservationSemanticScan* scan, const std::optional<LocalFix>& fix);

	/** Whether the motion since the last scored scan calls for scoring this one (and, if so,
	 * starts counting again). */
	bool scanDue(const mrpt::poses::CPose2D& odometryIncrement);

	/** Systematic resampling to options.particles when the ESS is low; true if it resampled. */
	bool resampleIfNeeded(mrpt::random::CRandomGenerator& rng);

	/** Turns the whole set round when the GPS evidence for the reversed track is decisive
	 * (ReversedTrackEvidence), else moves it one row over when the evidence for that is
	 * (AcrossRowEvidence), else replaces the least likely particles by copies one vine spacing
	 * along the rows (AliasingHypotheses); returns how many particles moved or were replaced. */
	std::size_t injectHypotheses(mrpt::random::CRandomGenerator& rng);
	/** What the last injectHypotheses() did to the whole set. */
	WholeSetMove lastWholeSetMove() const { return m_lastWholeSetMove; }

	/** The set's weighted mean. */
	FilterEstimate estimate() const;
	/** `ofTheSet` (estimate()) moved by the expected shift across the rows that the GPS evidence
	 * gives the set's track, with that shift's spread added to the covariance. The set holds one
	 * corridor and moves to another only on decisive evidence; until then this is the
	 * least-squares estimate over the corridors. */
	FilterEstimate overCorridors(FilterEstimate ofTheSet) const;

	/** From now on every step records the particles' ancestry, for smoothedTrajectory(). */
	void keepGenealogy();
	/** Every step recorded since keepGenealogy(), each weighted by what the current particles
	 * that descend from it weigh (empty without keepGenealogy()). */
	std::vector<PoseGaussian> smoothedTrajectory() const;
	double genealogyMegabytes() const { return m_genealogy ? m_genealogy->megabytes() : 0.0; }
	const std::vector<VineyardParticle>& particles() const { return m_particles; }
	const std::vector<double>& logWeights() const { return m_logW; }
	const CSemanticWallMap& map() const { return *m_map; }

   private:
	/** Scores the scan along the estimated track `track` and adds its evidence: for the pasts the
	 * copies along the rows would claim (`alongRows`, AliasingHypotheses::addShiftEvidence) and
	 * for the track one row either way (`acrossRows`, AcrossRowEvidence::scoreScan, weighted by
	 * `scanWeight`). */
	void scoreTranslatedScan(double timeS, const CObservationSemanticScan& scan, const mrpt::math::TPose2D& track,
		bool alongRows, bool acrossRows, double scanWeight);
	/** The shifts (a VineyardLayout of the map) computed once for both hypothesis halves. */
	VineyardParticleFilter(std::shared_ptr<const CSemanticWallMap> map, const TVineyardFilterOptions& filter,
		const TOdometryMotionOptions& motion, const TGpsErrorOptions& gps, const THypothesisOptions& hypotheses,
		const AliasingShifts& shifts);

	double normalisedEss() const;
	double maxLogWeight() const;  //!< the reference the linear weights are taken against

	std::shared_ptr<const CSemanticWallMap> m_map;
	TVineyardFilterOptions m_opt;
	OdometryMotionModel m_motion;
	GpsBiasModel m_gps;
	AliasingHypotheses m_hypotheses;
	AcrossRowEvidence m_acrossRows;
	ReversedTrackEvidence m_reversal;
	WholeSetMove m_lastWholeSetMove = WholeSetMove::None;
	double m_odometryTurn = 0;	//!< total |heading change| of the odometry since initialisation [rad]
	double m_odometryDistance = 0;	//!< total distance of the odometry since initialisation [m]
	std::optional<double> m_lastScanScoreS;  //!< when the scan was last scored at the track's translations [s]
	double m_movedSinceScan = 1e9, m_turnedSinceScan = 1e9;	 //!< the first scan is always scored
	std::vector<VineyardParticle> m_particles;
	std::vector<double> m_logW;
	std::optional<ParticleGenealogy> m_genealogy;
	// scratch, kept to avoid allocation per step
	std::vector<double> m_scratchW, m_logObs;
	std::vector<double> m_scanWeight;  //!< the weight each particle's update gave the scan (1 - alpha)
	std::vector<int> m_nSem;
	std::vector<VineyardParticle> m_scratchParticles;
};
}  // namespace spf
