#include "libspf/localization/VineyardParticleFilter.h"

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/bits_math.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"
#include "libspf/map/CSemanticWallMap.h"

namespace spf
{
namespace
{
double wrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

void TVineyardFilterOptions::validate() const
{
	const OptionCheck require("filter");
	require(particles >= 10 && particles <= 100000, "particles must be in [10, 100000]");
	require(init_particles >= 10 && init_particles <= 1000000, "init_particles must be in [10, 1000000]");
	require(init_sigma_scale, NumericRange::leftOpen(0, 100), "init_sigma_scale must be in (0, 100]");
	require(resample_ess, NumericRange::leftOpen(0, 1), "resample_ess must be in (0, 1]");
	require(update_min_d, NumericRange::rightOpen(0, 100), "update_min_d must be in [0, 100) m");
	require(update_min_a_deg, NumericRange::closed(0, 360), "update_min_a_deg must be in [0, 360]");
}

void TVineyardFilterOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section)
{
	// Read as doubles first: a negative or fractional count must be refused, not wrapped.
	const double n = readNumber(source, section, "particles", static_cast<double>(particles));
	const double n0 = readNumber(source, section, "init_particles", static_cast<double>(init_particles));
	if (!(n >= 10 && n <= 100000 && n == std::floor(n))) throw Error("filter: particles must be an integer in [10, 100000]");
	if (!(n0 >= 10 && n0 <= 1000000 && n0 == std::floor(n0)))
		throw Error("filter: init_particles must be an integer in [10, 1000000]");
	particles = static_cast<std::size_t>(n);
	init_particles = static_cast<std::size_t>(n0);
	init_sigma_scale = readNumber(source, section, "init_sigma_scale", init_sigma_scale);
	resample_ess = readNumber(source, section, "resample_ess", resample_ess);
	update_min_d = readNumber(source, section, "update_min_d", update_min_d);
	update_min_a_deg = readNumber(source, section, "update_min_a_deg", update_min_a_deg);
	validate();
}

void TVineyardFilterOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	c.write(s, "particles", static_cast<uint64_t>(particles), 30, 30, "sample size after the first resampling");
	c.write(s, "init_particles", static_cast<uint64_t>(init_particles), 30, 30, "particles drawn around the first fix");
	MRPT_SAVE_CONFIG_VAR_COMMENT(init_sigma_scale, "initial spread = this x the first fix's sigma");
	MRPT_SAVE_CONFIG_VAR_COMMENT(resample_ess, "resample below this normalised ESS");
	MRPT_SAVE_CONFIG_VAR_COMMENT(update_min_d, "[m] travel before the next scan is scored");
	MRPT_SAVE_CONFIG_VAR_COMMENT(update_min_a_deg, "[deg] or turn before the next scan is scored");
}

VineyardParticleFilter::VineyardParticleFilter(std::shared_ptr<const CSemanticWallMap> map,
	const TVineyardFilterOptions& filter, const TOdometryMotionOptions& motion, const TGpsErrorOptions& gps,
	const THypothesisOptions& hypotheses)
	: VineyardParticleFilter(map, filter, motion, gps, hypotheses,
		  map ? aliasingShiftsOf(map->geometry()) : AliasingShifts{})
{
}

VineyardParticleFilter::VineyardParticleFilter(std::shared_ptr<const CSemanticWallMap> map,
	const TVineyardFilterOptions& filter, const TOdometryMotionOptions& motion, const TGpsErrorOptions& gps,
	const THypothesisOptions& hypotheses, const AliasingShifts& shifts)
	: m_map(map),
	  m_opt(filter),
	  m_motion(motion),
	  m_gps(gps),
	  m_hypotheses(hypotheses, shifts),
	  m_acrossRows(hypotheses, shifts),
	  m_reversal(hypotheses.reversal, gps.bias_tau_s)
{
	if (!m_map) throw Error("filter: no map");
	m_opt.validate();
	motion.validate();
}

void VineyardParticleFilter::initialise(const LocalFix& fix, mrpt::random::CRandomGenerator& rng)
{
	const double sigma = m_opt.init_sigma_scale * fix.sigma;
	m_particles.resize(m_opt.init_particles);
	m_logW.assign(m_particles.size(), 0.0);
	for (auto& p : m_particles)
	{
		p.x = fix.position.x + rng.drawGaussian1D(0, sigma);
		p.y = fix.position.y + rng.drawGaussian1D(0, sigma);
		// Rows are parallel and look alike both ways: motion against the GPS and the walls
		// resolve the heading.
		p.phi = rng.drawUniform(-M_PI, M_PI);
		m_motion.drawRotationScale(p, rng);
		m_motion.drawTranslationScale(p, rng);
		p.biasX = p.biasY = 0;
		p.lineage = kNoLineage;
		p.pastShiftX = p.pastShiftY = 0;
		p.alongEvidenceOn = p.alongEvidenceBack = 0;
	}
	m_gps.reset();
	m_acrossRows.reset();
	m_reversal.reset();
	m_lastScanScoreS.reset();
	m_odometryTurn = 0;
	m_odometryDistance = 0;
}

void VineyardParticleFilter::predict(const mrpt::poses::CPose2D& increment, mrpt::random::CRandomGenerator& rng)
{
	m_odometryTurn += std::abs(increment.phi());
	m_odometryDistance += std::hypot(increment.x(), increment.y());
	for (auto& p : m_particles) m_motion.propagate(p, increment, rng);
}

VineyardParticleFilter::UpdateStats VineyardParticleFilter::update(
	double timeS, const CObservationSemanticScan* scan, const std::optional<LocalFix>& fix)
{
	UpdateStats stats;
	if (scan && scan->hasGps) throw Error("filter: the semantic scan must not carry the GPS fix (it is scored with its bias)");
	if (m_genealogy)
	{
		// The track the whole-set moves judge the recorded poses against: the estimate as
		// the set stands before this update.
		const auto prior = estimate().pose;
		m_genealogy->record(timeS, m_particles, mrpt::math::TPoint2D(prior.x, prior.y));
	}
	const auto t0 = std::chrono::steady_clock::now();
	const std::size_t n = m_particles.size();
	m_logObs.resize(n);
	m_nSem.resize(n);
	const bool scoreShifts = scan && m_hypotheses.makesCopies();
	if (scoreShifts) m_scanWeight.assign(n, 1.0);
	LikelihoodBreakdown b;
	for (std::size_t i = 0; i < n; ++i)
	{
		const auto& p = m_particles[i];
		if (scan)
		{
			m_logObs[i] = m_map->evaluate(*scan, mrpt::poses::CPose2D(p.x, p.y, p.phi), &b);
			m_nSem[i] = b.nSem;
		}
		else
		{
			m_logObs[i] = 0;
			m_nSem[i] = 0;
		}
	}
	stats.likelihoodMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

	const auto& opt = m_map->likelihoodOptions;
	bool gpsTerm = false;
	double S = 0, decay = 1;
	if (fix && opt.use_gps)
	{
		decay = m_gps.predict(timeS);
		S = m_gps.innovationVariance(fix->sigma);
		for (auto& p : m_particles)
		{
			p.biasX *= decay;
			p.biasY *= decay;
		}
		gpsTerm = true;
	}
	// Heavy tails (multipath): beyond outlier_sigmas a fix does not move a particle's bias
	// estimate, and its weight follows a Student-t, which keeps pulling a set that is far off.
	const double k2 = m_gps.options().outlier_sigmas * m_gps.options().outlier_sigmas;
	std::size_t outliers = 0;
	double scanWeightSum = 0;
	for (std::size_t i = 0; i < n; ++i)
	{
		double inc = m_logObs[i];
		if (gpsTerm)
		{
			// Without a scan this step the GPS term stands alone, as in eq. (6) without beams.
			const double alpha = scan ? gpsAlpha(opt, m_nSem[i]) : 1.0;
			const double z2 = -2 * GpsBiasModel::logLikelihood(m_particles[i], fix->position, S);
			inc = (1 - alpha) * m_logObs[i] + alpha * GpsBiasModel::robustLogLikelihood(z2);
			if (scoreShifts) m_scanWeight[i] = 1 - alpha;
			scanWeightSum += 1 - alpha;
			if (z2 > k2) ++outliers;
			else m_gps.updateMean(m_particles[i], fix->position, S);
		}
		else scanWeightSum += 1;
		m_logW[i] += inc;
	}
	stats.gpsOutlier = gpsTerm && 2 * outliers > n;
	// The evidences are taken at the estimated track; scoring the shifted pasts leaves the
	// poses and weights, and so the estimate, as they are.
	const bool scoreTracks = gpsTerm && (m_acrossRows.enabled() || m_reversal.enabled());
	const bool scoreAcross = scan && m_acrossRows.enabled();
	const auto e = scoreShifts || scoreTracks || scoreAcross ? estimate().pose : mrpt::math::TPose2D();
	if (scoreShifts || scoreAcross) scoreTranslatedScan(timeS, *scan, e, scoreShifts, scoreAcross, n ? scanWeightSum / n : 1.0);
	if (scoreTracks)
	{
		// The fix weighs with the GPS model's own likelihood: eq. (6)'s alpha tempers the GPS
		// against the scan in the particles' weights, and these compare tracks on the fixes alone.
		const double P = m_gps.biasVariance(), k = m_gps.options().outlier_sigmas;
		m_acrossRows.scoreFix(timeS, {e.x, e.y}, fix->position, S, decay, P, k);
		m_reversal.scoreFix(timeS, {e.x, e.y}, fix->position, S, decay, P, k);
	}
	if (gpsTerm)
	{
		m_gps.updateCovariance(S);
		stats.gpsUsed = true;
	}
	stats.ess = normalisedEss();
	return stats;
}

void VineyardParticleFilter::scoreTranslatedScan(double timeS, const CObservationSemanticScan& scan,
	const mrpt::math::TPose2D& e, bool alongRows, bool acrossRows, double scanWeight)
{
	// One evaluation of the scan at the estimated track and at its translations, sharing the
	// rays' directions:
	// - whole vine spacings along the rows: the copies along the rows claim their source's past
	//   one vine spacing over, so a copy pays what its claimed past saw. Scored along the
	//   estimated track (the set's along-row modes), not at each particle: that would cost two
	//   more likelihood evaluations per particle, and a straggler in another corridor would
	//   lend its copies its own luck (docs/localization.md);
	// - one row spacing either way: interior corridors look alike to the scan, the outer ones
	//   do not, so a shift off the edge of the vineyard, or from the edge corridor inwards, is
	//   seen at once.
	constexpr std::size_t kAlong = AliasingHypotheses::kScoredModes;
	std::array<mrpt::math::TPoint2D, kAlong + 2> moves{};
	std::array<double, kAlong + 2> scores{};
	std::size_t count = 0;
	if (alongRows)
		for (const auto& t : m_hypotheses.scoredTranslations()) moves[count++] = t;
	else moves[count++] = {0, 0};
	const std::size_t track = alongRows ? kAlong / 2 : 0;  // k = 0 of the along-row modes
	if (acrossRows)
	{
		const auto step = m_acrossRows.step();
		moves[count++] = {-step.x, -step.y};
		moves[count++] = step;
	}
	m_map->evaluateTranslated(scan, mrpt::poses::CPose2D(e), moves.data(), count, scores.data());
	// Remembered as long as a bias mean remembers its fixes: the horizon over which a copy's
	// shifted bias explains its source's fixes.
	const double decay =
		m_lastScanScoreS ? std::exp(-(timeS - *m_lastScanScoreS) / m_gps.options().bias_tau_s) : 1.0;
	m_lastScanScoreS = timeS;
	if (alongRows)
	{
		AliasingHypotheses::ModeScores along{};
		std::copy_n(scores.begin(), kAlong, along.begin());
		m_hypotheses.addShiftEvidence(m_particles, {e.x, e.y}, along, m_scanWeight, decay);
	}
	if (acrossRows) m_acrossRows.scoreScan({scores[track], scores[count - 2], scores[count - 1]}, scanWeight, decay);
}

bool VineyardParticleFilter::scanDue(const mrpt::poses::CPose2D& inc)
{
	m_movedSinceScan += std::hypot(inc.x(), inc.y());
	m_turnedSinceScan += std::abs(inc.phi());
	if (m_movedSinceScan < m_opt.update_min_d && m_turnedSinceScan < mrpt::DEG2RAD(m_opt.update_min_a_deg)) return false;
	m_movedSinceScan = m_turnedSinceScan = 0;
	return true;
}

double VineyardParticleFilter::maxLogWeight() const
{
	return m_logW.empty() ? 0.0 : *std::max_element(m_logW.begin(), m_logW.end());
}

double VineyardParticleFilter::normalisedEss() const
{
	const double maxW = maxLogWeight();
	double s = 0, s2 = 0;
	for (double lw : m_logW)
	{
		const double w = std::exp(lw - maxW);
		s += w;
		s2 += w * w;
	}
	return s * s / (s2 * static_cast<double>(m_logW.size()));
}

bool VineyardParticleFilter::resampleIfNeeded(mrpt::random::CRandomGenerator& rng)
{
	// The larger initial set shrinks to `particles` at its first resampling.
	if (normalisedEss() >= m_opt.resample_ess) return false;
	const std::size_t n = m_particles.size(), out = m_opt.particles;
	const double maxW = maxLogWeight();
	m_scratchW.resize(n);
	double total = 0;
	for (std::size_t i = 0; i < n; ++i) total += (m_scratchW[i] = std::exp(m_logW[i] - maxW));
	// Systematic resampling: one uniform draw, `out` evenly spaced pointers into the CDF.
	const double step = total / static_cast<double>(out);
	double u = rng.drawUniform(0.0, step), cum = m_scratchW[0];
	m_scratchParticles.clear();
	m_scratchParticles.reserve(out);
	std::size_t i = 0;
	for (std::size_t k = 0; k < out; ++k, u += step)
	{
		while (u > cum && i + 1 < n) cum += m_scratchW[++i];
		m_scratchParticles.push_back(m_particles[i]);
	}
	m_particles.swap(m_scratchParticles);
	m_logW.assign(out, 0.0);
	if (m_odometryTurn < kUninformedTurnRad)
		for (auto& p : m_particles) m_motion.drawRotationScale(p, rng);
	if (m_odometryDistance < kUninformedDistanceM)
		for (auto& p : m_particles) m_motion.drawTranslationScale(p, rng);
	return true;
}

std::size_t VineyardParticleFilter::injectHypotheses(mrpt::random::CRandomGenerator& rng)
{
	m_lastWholeSetMove = WholeSetMove::None;
	if (const auto turn = m_reversal.decisiveReversal())
	{
		m_lastWholeSetMove = WholeSetMove::TurnedRound;
		const auto& c = turn->centre;
		for (auto& p : m_particles)
		{
			p.x = 2 * c.x - p.x, p.y = 2 * c.y - p.y;
			p.phi = wrapPi(p.phi + M_PI);
			p.biasX += turn->bias.x, p.biasY += turn->bias.y;
			// What the scans said of pasts one vine along was said of the unturned track.
			p.alongEvidenceOn = p.alongEvidenceBack = 0;
		}
		// The rows either side of the unturned track are no alternatives to the turned one:
		// the evidence about the turned track's neighbours starts from the fixes it explains.
		m_acrossRows.reset(turn->biasSince);
		for (std::size_t k = 0; k < turn->fixes.size(); ++k)
		{
			const auto& f = turn->fixes[k];
			m_acrossRows.scoreFix(f.t, f.estimate, f.fix, f.S, k == 0 ? 1.0 : f.decay, f.P, m_gps.options().outlier_sigmas);
		}
		if (m_genealogy) m_genealogy->reflectPastSince(turn->since, c);
		return m_particles.size();
	}
	if (const auto move = m_acrossRows.decisiveMove())
	{
		m_lastWholeSetMove = WholeSetMove::AcrossRows;
		for (auto& p : m_particles)
		{
			p.x += move->shift.x, p.y += move->shift.y;
			p.biasX += move->bias.x, p.biasY += move->bias.y;
		}
		// The evidence says since when the track was one row off: the recorded past moves too.
		if (m_genealogy) m_genealogy->shiftPastSince(move->since, move->shift);
		return m_particles.size();
	}
	const double sb2 = m_gps.options().bias_sigma * m_gps.options().bias_sigma;
	const double meanVariance = m_map->likelihoodOptions.use_gps ? std::max(0.0, sb2 - m_gps.biasVariance()) : 0.0;
	return m_hypotheses.inject(m_particles, m_logW, meanVariance, rng);
}

void VineyardParticleFilter::keepGenealogy()
{
	// A copy's claim is that its source's whole past was one vine over: the smoother moves all of
	// it. (The copy paid for the recent part of that past with the scans, AliasingHypotheses;
	// fading the claim with the bias's tau instead was worse, docs/localization.md.)
	m_genealogy.emplace();
}

std::vector<PoseGaussian> VineyardParticleFilter::smoothedTrajectory() const
{
	if (!m_genealogy || m_genealogy->steps() == 0) return {};
	return m_genealogy->smooth(m_particles, m_logW);
}

FilterEstimate VineyardParticleFilter::overCorridors(FilterEstimate ofTheSet) const
{
	const auto shift = m_acrossRows.shiftPosterior();
	ofTheSet.pose.x += shift.mean.x, ofTheSet.pose.y += shift.mean.y;
	ofTheSet.cov(0, 0) += shift.varXX, ofTheSet.cov(1, 1) += shift.varYY;
	ofTheSet.cov(0, 1) += shift.varXY, ofTheSet.cov(1, 0) += shift.varXY;
	return ofTheSet;
}

FilterEstimate VineyardParticleFilter::estimate() const
{
	FilterEstimate e;
	const std::size_t n = m_particles.size();
	e.particles = n;
	if (n == 0) return e;
	const double maxW = maxLogWeight();
	double sw = 0, sx = 0, sy = 0, ss = 0, sc = 0, sk = 0, sk2 = 0, st = 0, st2 = 0, sbx = 0, sby = 0;
	for (std::size_t i = 0; i < n; ++i)
	{
		const auto& p = m_particles[i];
		const double w = std::exp(m_logW[i] - maxW);
		sw += w;
		sx += w * p.x;
		sy += w * p.y;
		ss += w * std::sin(p.phi);
		sc += w * std::cos(p.phi);
		sk += w * p.rotationScale;
		sk2 += w * p.rotationScale * p.rotationScale;
		st += w * p.translationScale;
		st2 += w * p.translationScale * p.translationScale;
		sbx += w * p.biasX;
		sby += w * p.biasY;
	}
	e.pose = {sx / sw, sy / sw, std::atan2(ss, sc)};
	e.rotationScale = sk / sw;
	e.rotationScaleStd = std::sqrt(std::max(0.0, sk2 / sw - e.rotationScale * e.rotationScale));
	e.translationScale = st / sw;
	e.translationScaleStd = std::sqrt(std::max(0.0, st2 / sw - e.translationScale * e.translationScale));
	e.gpsBias = {sbx / sw, sby / sw};
	e.cov.setZero();
	for (std::size_t i = 0; i < n; ++i)
	{
		const auto& p = m_particles[i];
		const double w = std::exp(m_logW[i] - maxW) / sw;
		const double d[3] = {p.x - e.pose.x, p.y - e.pose.y, wrapPi(p.phi - e.pose.phi)};
		for (int r = 0; r < 3; ++r)
			for (int c = 0; c < 3; ++c) e.cov(r, c) += w * d[r] * d[c];
	}
	return e;
}
}  // namespace spf
