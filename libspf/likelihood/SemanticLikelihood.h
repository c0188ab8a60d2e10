#pragma once
// The semantic + GPS observation likelihood of the paper (eqs. 3-7), per particle.
// Exact formulas, the N_sem definition and every option: docs/likelihood.md.

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/poses/CPose2D.h>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/geometry/WallIndex.h"
#include "libspf/obs/CObservationSemanticScan.h"

namespace spf
{
class LandmarkIndex;
/** Options of the likelihood; ini keys are the member names (section e.g.
 * `[MetricMap_semanticWalls_00_likelihoodOpts]`). Defaults are the paper's. */
struct TSemanticLikelihoodOptions : public mrpt::config::CLoadableOptions
{
	double sigma_obs = 0.05;  //!< [m] range error std. dev. of a correct hit
	double lambda_h = 4.0;	//!< [m] penalty "range error" of a wrong-class hit
	double lambda_m = 4.0;	//!< [m] penalty "range error" of a miss
	double max_range = 5.0;	 //!< [m] ray length (also limited by the scan's maxRange)
	/** Class weights omega: artificial poles are trusted most, then trunks, then the
	 * unlabelled background. */
	double weight_pole = 1.0, weight_trunk = 0.7, weight_background = 0.2;
	bool use_background = true;	 //!< use background beams (hit / miss only)
	/** [m] if > 0, the range error of a hit counts at most this much, so a hit far off in
	 * range (a return from behind a see-through wall, clutter) never costs more than a miss
	 * would at the same value. 0: unbounded Gaussian, as eq. (3). */
	double range_error_cap = 0;
	/** Point-landmark term (an extension; 0 = off, the paper): each landmark centre the
	 * front-end detected is scored by its distance d to the nearest surveyed landmark,
	 * -min(d, landmark_gate)^2 / (2 landmark_sigma^2), averaged over the detections and added
	 * to log p_obs with this weight. Walls constrain across the rows; points also along them. */
	double landmark_weight = 0;
	double landmark_sigma = 0.15;  //!< [m]
	double landmark_gate = 0.5;	 //!< [m] distance at which a detection counts as unexplained
	/** Match a detection only against surveyed landmarks of its own class (a detected post
	 * against posts, a trunk against trunks). Class-blind matching is periodic with the vine
	 * spacing, so a pose one vine along fits every trunk; posts break that symmetry. */
	bool landmark_match_class = false;

	/** Multiplies log p_obs (beams and landmark points). Eq. (4) averages over the beams, so
	 * a whole scan weighs like one beam; 1: the paper. */
	double obs_scale = 1.0;

	bool use_gps = true;  //!< add the GPS term when the scan carries a fix
	double gps_sigma = 0;  //!< [m] per axis; <= 0: the fix's own stated sigma
	/** If > 0, a fix farther than this many sigmas from the particle costs no more than at
	 * that distance: GPS outliers (multipath, heavy tails) then cannot drag the particle set
	 * towards them. 0: plain Gaussian, the paper. */
	double gps_outlier_k = 0;
	double alpha_K = 4;	 //!< K of eq. (7)
	double alpha_min = 0.05, alpha_max = 0.95;	//!< clamp of alpha
	bool adaptive_alpha = true;	 //!< alpha from N_sem per particle (eq. 7), else static_alpha
	/** What N_sem counts. true (the paper's "per particle"): the semantic beams that hit a wall
	 * of their class from this particle. false: the semantic beams of the observation, the
	 * same for every particle — per-particle counting lowers the semantic weight exactly for
	 * the particles that explain the semantics worst (docs/likelihood.md). */
	bool alpha_per_particle = true;
	double static_alpha = 0.5;

	/** Throws spf::Error naming the bad option. */
	void validate() const;
	double classWeight(LandmarkClass c) const;

	void loadFromConfigFile(
		const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void saveToConfigFile(
		mrpt::config::CConfigFileBase& target, const std::string& section) const override;
};

bool operator==(const TSemanticLikelihoodOptions& a, const TSemanticLikelihoodOptions& b);
inline bool operator!=(const TSemanticLikelihoodOptions& a, const TSemanticLikelihoodOptions& b)
{
	return !(a == b);
}

/** What one evaluation counted and computed, for diagnostics. */
struct LikelihoodBreakdown
{
	int correctHits = 0;  //!< semantic beams hitting a wall of their class
	int wrongHits = 0;	//!< semantic beams hitting a wall of another class
	int misses = 0;	 //!< semantic beams hitting nothing within range
	int backgroundHits = 0, backgroundMisses = 0;
	int freeSpaceHits = 0;	//!< free-space beams (no return within range) crossing a wall; not in N
	int beamsUsed = 0;	//!< N of eq. (4)
	int landmarksUsed = 0;  //!< detections scored by the point-landmark term
	double logPLandmarks = 0;  //!< that term before its weight
	int nSem = 0;  //!< N_sem of eq. (7): correctHits, or the scan's semantic beams (alpha_per_particle = false)
	double alpha = 0;  //!< the GPS weight used (0 when no GPS term)
	bool gpsUsed = false;
	double logPObs = 0, logPGps = 0, total = 0;
};

/** alpha of eq. (6) for a particle with `nSem` of eq. (7): adaptive (eq. 7) or static. */
double gpsAlpha(const TSemanticLikelihoodOptions& options, int nSem);

/** log L of eq. (6) for a robot at `robotPose` (map frame); beams are cast from
 * robotPose (+) the 2D part of obs.sensorPose. Always finite. No allocation once warm. */
double semanticLogLikelihood(
	const WallIndex& index, const TSemanticLikelihoodOptions& options, const GeoOrigin& origin,
	const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
	LikelihoodBreakdown* breakdown = nullptr, const LandmarkIndex* landmarks = nullptr);

/** semanticLogLikelihood at `count` poses: robotPose moved by each of `translations` (map
 * frame), heading unchanged, into out[0..count). The same values as one call per pose; the rays'
 * directions, which depend on the heading only, are computed once. */
void semanticLogLikelihoodTranslated(const WallIndex& index, const TSemanticLikelihoodOptions& options,
	const GeoOrigin& origin, const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
	const mrpt::math::TPoint2D* translations, std::size_t count, double* out,
	const LandmarkIndex* landmarks = nullptr);

/** Returned for poses the likelihood cannot evaluate (non-finite coordinates): far below
 * any real value, yet finite so that sums over maps and observations stay finite. */
constexpr double kUnusablePoseLogLikelihood = -1e30;
}  // namespace spf
