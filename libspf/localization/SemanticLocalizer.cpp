#include "libspf/localization/SemanticLocalizer.h"

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/random/random_shuffle.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "libspf/core/Error.h"
#include "libspf/geometry/Umeyama.h"
#include "libspf/geometry/VineyardLayout.h"

namespace spf
{
namespace
{
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double wrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/** Median (upper, for an even count) of `field` over a non-empty container. */
template <typename Container, typename Field>
double medianOf(const Container& items, Field field)
{
	std::vector<double> v;
	v.reserve(items.size());
	for (const auto& item : items) v.push_back(field(item));
	std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
	return v[v.size() / 2];
}
}  // namespace

// MRPT's MCL with the time spent in the map's likelihood measured: the particle loop is
// sequential, so a plain accumulator is safe.
class SemanticLocalizer::CTimedMCL : public mrpt::slam::CMonteCarloLocalization2D
{
   public:
	using CMonteCarloLocalization2D::CMonteCarloLocalization2D;
	mutable double likelihoodMs = 0;

	double PF_SLAM_computeObservationLikelihoodForParticle(
		const mrpt::bayes::CParticleFilter::TParticleFilterOptions& PF_options, const size_t particleIndexForMap,
		const mrpt::obs::CSensoryFrame& observation, const mrpt::poses::CPose3D& x) const override
	{
		const auto t0 = Clock::now();
		const double v = CMonteCarloLocalization2D::PF_SLAM_computeObservationLikelihoodForParticle(
			PF_options, particleIndexForMap, observation, x);
		likelihoodMs += msSince(t0);
		return v;
	}
};

SemanticLocalizer::SemanticLocalizer(
	std::shared_ptr<const CSemanticWallMap> map, const TLocalizerOptions& options, std::uint64_t seed)
	: m_map(std::move(map)), m_options(options), m_pdf(std::make_unique<CTimedMCL>(1))
{
	if (!m_map) throw Error("localiser: no map");
	// MRPT's filter draws motion noise and resamples with its global generator: replace it
	// by a freshly seeded one (randomize() alone keeps a cached Gaussian draw), so that a run
	// is reproducible for a seed. Our own draws use a separate generator.
	mrpt::random::getRandomGenerator() = mrpt::random::CRandomGenerator(static_cast<uint32_t>(seed));
	m_rng = mrpt::random::CRandomGenerator(static_cast<uint32_t>(seed ^ 0x9e3779b9u));

	m_options.pf.adaptiveSampleSize = m_options.adaptiveSampleSize;
	m_pf.m_options = m_options.pf;
	m_pdf->options.metricMap = m_map;
	m_pdf->options.KLD_params = m_options.kld;
	m_pf.setVerbosityLevel(mrpt::system::LVL_ERROR);

	// The row spacing serves the corridor shadows, the recovery's corridor copies and the switch.
	if (m_options.aliasingFraction > 0 || m_options.recoveryCorridorShare > 0 || m_options.corridorSwitch)
	{
		try
		{
			// Median spacing between adjacent rows, along the mean row normal.
			const VineyardLayout layout(m_map->geometry());
			const auto& rows = layout.rows();
			std::vector<double> spacing;
			Eigen::Vector2d normal = Eigen::Vector2d::Zero();
			for (std::size_t k = 0; k + 1 < rows.size(); ++k)
			{
				spacing.push_back((rows[k + 1].centre - rows[k].centre).dot(rows[k].normal));
				normal += rows[k].normal;
			}
			normal.normalize();
			const double s = medianOf(spacing, [](double d) { return d; });
			m_corridorShift = mrpt::math::TPoint2D(s * normal.x(), s * normal.y());
			// Along the rows, the landmarks repeat every vine spacing: the second aliasing.
			std::vector<double> gaps;
			const auto& lms = m_map->geometry().landmarks;
			for (std::size_t i = 0; i + 1 < lms.size(); ++i)
				if (lms[i].row == lms[i + 1].row) gaps.push_back(std::hypot(lms[i + 1].x - lms[i].x, lms[i + 1].y - lms[i].y));
			if (!gaps.empty() && m_options.aliasingAlong)
			{
				const double g = medianOf(gaps, [](double d) { return d; });
				m_alongShift = mrpt::math::TPoint2D(-g * normal.y(), g * normal.x());
			}
		}
		catch (const Error&)
		{
			// fewer than two rows: no aliasing to guard against
		}
	}
}

std::vector<std::size_t> SemanticLocalizer::leastLikely(std::size_t n) const
{
	const auto& parts = m_pdf->m_particles;
	std::vector<std::size_t> order(parts.size());
	std::iota(order.begin(), order.end(), 0);
	n = std::min(n, parts.size());
	std::partial_sort(order.begin(), order.begin() + n, order.end(),
		[&](std::size_t a, std::size_t b) { return parts[a].log_w < parts[b].log_w; });
	order.resize(n);
	std::sort(order.begin(), order.end());
	return order;
}

std::vector<double> SemanticLocalizer::weightCdf() const
{
	const auto& parts = m_pdf->m_particles;
	double maxLogW = -std::numeric_limits<double>::infinity();
	for (const auto& p : parts) maxLogW = std::max(maxLogW, p.log_w);
	std::vector<double> cdf(parts.size());
	double acc = 0;
	for (std::size_t i = 0; i < parts.size(); ++i) cdf[i] = (acc += std::exp(parts[i].log_w - maxLogW));
	return cdf;
}

std::size_t SemanticLocalizer::drawByWeightExcept(
	const std::vector<double>& cdf, const std::vector<std::size_t>& excluded)
{
	// `excluded` (sorted) never holds every particle: callers replace at most half of them.
	std::size_t src;
	do
		src = static_cast<std::size_t>(
			std::upper_bound(cdf.begin(), cdf.end(), m_rng.drawUniform(0.0, cdf.back())) - cdf.begin());
	while (src >= cdf.size() || std::binary_search(excluded.begin(), excluded.end(), src));
	return src;
}

void SemanticLocalizer::injectCorridorShadows()
{
	if (!m_corridorShift || m_options.aliasingFraction <= 0) return;
	if (!m_options.aliasingAcross && !m_alongShift) return;
	auto& parts = m_pdf->m_particles;
	const std::size_t n = static_cast<std::size_t>(std::floor(m_options.aliasingFraction * parts.size()));
	if (n == 0) return;
	const std::vector<std::size_t> replaced = leastLikely(n);
	const std::vector<double> cdf = weightCdf();  // sources drawn by weight among those that stay
	for (const std::size_t dst : replaced)
	{
		const std::size_t src = drawByWeightExcept(cdf, replaced);
		const uint32_t r = m_rng.drawUniform32bit();
		const double sign = (r & 1u) ? 1.0 : -1.0;
		mrpt::math::TPoint2D shift;
		double logWeight = m_options.aliasingLogWeight;
		if (m_alongShift && (!m_options.aliasingAcross || (r & 2u)))
		{
			shift = {sign * m_alongShift->x, sign * m_alongShift->y};
			logWeight = m_options.aliasingAlongLogWeight;
		}
		else
		{
			const int k = 1 + static_cast<int>((r >> 2) % static_cast<uint32_t>(m_options.aliasingMaxCorridors));
			shift = {sign * k * m_corridorShift->x, sign * k * m_corridorShift->y};
		}
		parts[dst].d.x = parts[src].d.x + shift.x;
		parts[dst].d.y = parts[src].d.y + shift.y;
		parts[dst].d.phi = parts[src].d.phi;
		parts[dst].log_w = parts[src].log_w + logWeight;
	}
}

int SemanticLocalizer::maybeSwitchCorridor(double timeS, const CObservationSemanticScan& scan,
	const mrpt::math::TPoint2D& fix, const mrpt::math::TPose2D& estimate)
{
	if (!m_options.corridorSwitch || !m_corridorShift) return 0;
	const double forget =
		m_switchLastS ? std::exp(-std::max(0.0, timeS - *m_switchLastS) / m_options.corridorSwitchMemoryS) : 1.0;
	m_switchLastS = timeS;
	const double sigma = m_options.fixSigma(scan.gpsSigma);
	const double rx = estimate.x - fix.x, ry = estimate.y - fix.y;
	int best = 0;
	for (int k = 0; k < 2; ++k)
	{
		// log N(fix; estimate + shift) - log N(fix; estimate), per fix
		const double sign = k == 0 ? -1.0 : 1.0;
		const double sx = rx + sign * m_corridorShift->x, sy = ry + sign * m_corridorShift->y;
		// Floored at -threshold: agreement in the past (with a GPS whose bias is correlated over
		// tens of seconds) must not delay leaving a corridor the recent fixes contradict.
		m_switchEvidence[k] = std::max(-m_options.corridorSwitchThreshold,
			forget * m_switchEvidence[k] + (rx * rx + ry * ry - sx * sx - sy * sy) / (2 * sigma * sigma));
		if (m_switchEvidence[k] > m_options.corridorSwitchThreshold &&
			(best == 0 || m_switchEvidence[k] > m_switchEvidence[best > 0 ? 1 : 0]))
			best = k == 0 ? -1 : 1;
	}
	if (best == 0) return 0;
	const mrpt::math::TPoint2D shift(best * m_corridorShift->x, best * m_corridorShift->y);
	// Only into a corridor whose semantics fit as well: beyond the outer rows they do not.
	LikelihoodBreakdown here, there;
	m_map->evaluate(scan, mrpt::poses::CPose2D(estimate), &here);
	m_map->evaluate(
		scan, mrpt::poses::CPose2D(estimate.x + shift.x, estimate.y + shift.y, estimate.phi), &there);
	if (there.logPObs < here.logPObs - m_options.corridorSwitchSemanticMargin) return 0;
	for (auto& p : m_pdf->m_particles)
	{
		p.d.x += shift.x;
		p.d.y += shift.y;
	}
	m_switchEvidence[0] = m_switchEvidence[1] = 0;
	m_residuals.clear();  // the residuals were those of the old corridor
	return best;
}

SemanticLocalizer::~SemanticLocalizer() = default;

const mrpt::slam::CMonteCarloLocalization2D& SemanticLocalizer::particles() const { return *m_pdf; }

void SemanticLocalizer::initialiseAround(const mrpt::math::TPoint2D& fix, double sigma, std::size_t count)
{
	// Position from the fix and its stated accuracy; heading unknown: uniform. Rows are
	// parallel, so heading is resolved by motion against the GPS and the walls.
	auto& parts = m_pdf->m_particles;
	parts.resize(count);
	for (auto& p : parts)
	{
		p.d.x = fix.x + m_rng.drawGaussian1D(0, sigma);
		p.d.y = fix.y + m_rng.drawGaussian1D(0, sigma);
		p.d.phi = m_rng.drawUniform(-M_PI, M_PI);
		p.log_w = 0;
	}
	m_initialised = true;
}

std::size_t SemanticLocalizer::maybeReseed(
	double timeS, const CObservationSemanticScan& scan, const mrpt::math::TPoint2D& fix)
{
	if (!m_options.recoveryEnabled || m_options.recoveryFraction <= 0) return 0;
	// The normalised squared residuals of the window: chi-square with 2 dof (mean 2, median
	// 1.39) when estimate and fixes agree, much larger when the filter sits in the wrong place.
	while (!m_residuals.empty() && m_residuals.front().t < timeS - m_options.recoveryWindowS)
		m_residuals.pop_front();
	if (m_residuals.size() < 3 || timeS - m_lastReseedS < m_options.recoveryCooldownS) return 0;
	// The median ignores a few outlying fixes (heavy-tailed GPS errors), which alone can
	// lift the mean over the threshold while the set is in the right place.
	const double statistic = m_options.recoveryMedian
		? medianOf(m_residuals, [](const GpsResidual& r) { return r.z2; })
		: std::accumulate(m_residuals.begin(), m_residuals.end(), 0.0,
			  [](double a, const GpsResidual& r) { return a + r.z2; }) / static_cast<double>(m_residuals.size());
	if (statistic < m_options.recoveryThreshold) return 0;

	auto& parts = m_pdf->m_particles;
	const std::size_t n = std::min(parts.size() / 2,
		static_cast<std::size_t>(std::round(m_options.recoveryFraction * parts.size())));
	if (n == 0) return 0;
	// Replace the least likely particles.
	const std::vector<std::size_t> replaced = leastLikely(n);
	double meanLogW = 0;
	for (const auto& p : parts) meanLogW += p.log_w;
	meanLogW /= static_cast<double>(parts.size());

	// A share of them: copies of the set moved by the whole number of row spacings that
	// brings it closest to the fixes. In a wrong corridor the set fits the semantics as well
	// there as it would in the right one, so such copies compete at equal weight and the GPS
	// decides over the next steps; random draws around the fix rarely land as well fitted.
	std::size_t nCopies = 0;
	int corridors = 0;
	if (m_corridorShift)
	{
		const double s2 = m_corridorShift->x * m_corridorShift->x + m_corridorShift->y * m_corridorShift->y;
		// Median offset, per axis: robust to outliers and to the window's older fixes from
		// before the set went astray.
		const double offX = medianOf(m_residuals, [](const GpsResidual& r) { return r.dx; });
		const double offY = medianOf(m_residuals, [](const GpsResidual& r) { return r.dy; });
		corridors = static_cast<int>(std::lround((offX * m_corridorShift->x + offY * m_corridorShift->y) / s2));
		if (corridors != 0)
			nCopies = static_cast<std::size_t>(std::round(m_options.recoveryCorridorShare * static_cast<double>(n)));
	}
	const std::vector<double> cdf = weightCdf();
	for (std::size_t k = 0; k < nCopies; ++k)
	{
		auto& p = parts[replaced[k]];
		const auto& src = parts[drawByWeightExcept(cdf, replaced)];
		p.d.x = src.d.x + corridors * m_corridorShift->x;
		p.d.y = src.d.y + corridors * m_corridorShift->y;
		p.d.phi = src.d.phi;
		p.log_w = src.log_w;
	}

	// The others around the fix, keeping the heading of the estimate (a wrong row or a
	// kidnap rarely flips the direction of travel along the rows).
	LocalizerStep est;
	computeEstimate(est);
	const double sigma = m_options.fixSigma(scan.gpsSigma);
	const double headingSigma = mrpt::DEG2RAD(m_options.recoveryHeadingSigmaDeg);
	for (std::size_t k = nCopies; k < n; ++k)
	{
		auto& p = parts[replaced[k]];
		p.d.x = fix.x + m_rng.drawGaussian1D(0, sigma);
		p.d.y = fix.y + m_rng.drawGaussian1D(0, sigma);
		// Every 1/f-th re-seeded particle (evenly spread, deterministic) drives the other way.
		const bool reverse = std::floor((k + 1) * m_options.recoveryReverseFraction) > std::floor(k * m_options.recoveryReverseFraction);
		p.d.phi = wrapPi(est.pose.phi + (reverse ? M_PI : 0.0) + m_rng.drawGaussian1D(0, headingSigma));
		p.log_w = meanLogW;
	}
	m_lastReseedS = timeS;
	m_residuals.clear();
	return n;
}

void SemanticLocalizer::alignHeadingFromMotion(
	const std::optional<mrpt::poses::CPose2D>& increment, const std::optional<mrpt::math::TPoint2D>& fix)
{
	if (m_headingAligned || m_options.headingAlignTravelM <= 0) return;
	if (increment)
	{
		m_odomSinceInit = m_odomSinceInit + *increment;
		m_travelSinceInit += std::hypot(increment->x(), increment->y());
	}
	if (!fix) return;
	m_alignPairs.emplace_back(mrpt::math::TPoint2D(m_odomSinceInit.x(), m_odomSinceInit.y()), *fix);
	if (m_travelSinceInit < m_options.headingAlignTravelM || m_alignPairs.size() < 3) return;

	// The odometry track is a rigid copy of the true one over a few metres; its best rigid
	// fit onto the fixes gives the heading that the fixes alone (noisy, unordered) cannot.
	Eigen::Matrix2Xd odo(2, m_alignPairs.size()), gps(2, m_alignPairs.size());
	for (std::size_t i = 0; i < m_alignPairs.size(); ++i)
	{
		odo.col(i) << m_alignPairs[i].first.x, m_alignPairs[i].first.y;
		gps.col(i) << m_alignPairs[i].second.x, m_alignPairs[i].second.y;
	}
	Sim2 T;
	try
	{
		T = umeyamaAlignment2D(odo, gps, false);
	}
	catch (const Error&)
	{
		return;	 // degenerate (e.g. all odometry at one spot): wait for more motion
	}
	const double heading = wrapPi(std::atan2(T.R(1, 0), T.R(0, 0)) + m_odomSinceInit.phi());
	const double headingSigma = mrpt::DEG2RAD(m_options.headingAlignSigmaDeg);
	// The heading is one more measurement: weight the particles by it, and give the ones
	// far off a heading drawn from it, keeping their positions (which GPS and semantics
	// have already shaped).
	for (auto& p : m_pdf->m_particles)
	{
		const double d = wrapPi(p.d.phi - heading);
		if (std::abs(d) > 3.0 * headingSigma)
		{
			p.d.phi = wrapPi(heading + m_rng.drawGaussian1D(0, headingSigma));
			p.log_w = -4.5;	 // as if at 3 sigma
		}
		else
			p.log_w = -0.5 * d * d / (headingSigma * headingSigma);
	}
	m_headingAligned = true;
	m_alignPairs.clear();
}

void SemanticLocalizer::computeEstimate(LocalizerStep& out) const
{
	// Weighted mean of the positions and circular mean of the headings: particles at
	// +179 and -179 degrees average to 180, not 0.
	const auto& parts = m_pdf->m_particles;
	double maxLogW = -std::numeric_limits<double>::infinity();
	for (const auto& p : parts) maxLogW = std::max(maxLogW, p.log_w);
	double sw = 0, sx = 0, sy = 0, ss = 0, sc = 0;
	std::vector<double> w(parts.size());
	for (std::size_t i = 0; i < parts.size(); ++i)
	{
		w[i] = std::exp(parts[i].log_w - maxLogW);
		sw += w[i];
		sx += w[i] * parts[i].d.x;
		sy += w[i] * parts[i].d.y;
		ss += w[i] * std::sin(parts[i].d.phi);
		sc += w[i] * std::cos(parts[i].d.phi);
	}
	out.pose = {sx / sw, sy / sw, std::atan2(ss, sc)};
	out.cov.setZero();
	for (std::size_t i = 0; i < parts.size(); ++i)
	{
		const double d[3] = {
			parts[i].d.x - out.pose.x, parts[i].d.y - out.pose.y, wrapPi(parts[i].d.phi - out.pose.phi)};
		for (int r = 0; r < 3; ++r)
			for (int c = 0; c < 3; ++c) out.cov(r, c) += w[i] / sw * d[r] * d[c];
	}
	out.particles = parts.size();
}

LocalizerStep SemanticLocalizer::step(
	double timeS, const std::optional<mrpt::poses::CPose2D>& odometryIncrement, const CObservationSemanticScan::Ptr& scan)
{
	if (!scan) throw Error("localiser: step without an observation");
	LocalizerStep out;
	std::optional<mrpt::math::TPoint2D> fix;
	if (scan->hasGps)
	{
		const auto enu = m_map->geometry().origin.toLocal(scan->gps);
		fix = mrpt::math::TPoint2D(enu.x, enu.y);
	}

	if (!m_initialised)
	{
		if (!fix) return out;  // wait for the first fix: never start from anything else
		const double sigma = m_options.fixSigma(scan->gpsSigma);
		initialiseAround(*fix, m_options.initSigmaScale * sigma,
			m_options.adaptiveSampleSize ? m_options.initParticles : m_options.fixedSampleSize);
	}

	bool alignedNow = false;
	if (!m_headingAligned)
	{
		alignHeadingFromMotion(odometryIncrement, fix);
		alignedNow = m_headingAligned;
	}

	mrpt::obs::CActionCollection actions;
	if (odometryIncrement)
	{
		mrpt::obs::CActionRobotMovement2D move;
		move.computeFromOdometry(*odometryIncrement, m_options.motion);
		move.timestamp = scan->timestamp;
		actions.insert(move);
	}
	else
	{
		// No odometry: a zero increment with the motion model's noise keeps the set alive.
		mrpt::obs::CActionRobotMovement2D move;
		move.computeFromOdometry(mrpt::poses::CPose2D(0, 0, 0), m_options.motion);
		actions.insert(move);
	}
	mrpt::obs::CSensoryFrame sf;
	if (m_options.landmarksAfterHeading && !m_headingAligned && m_options.headingAlignTravelM > 0 &&
		!scan->landmarks.empty())
	{
		auto withoutLandmarks = CObservationSemanticScan::Create(*scan);
		withoutLandmarks->landmarks.clear();
		sf.insert(withoutLandmarks);
	}
	else
		sf.insert(scan);

	const auto t0 = Clock::now();
	m_pdf->likelihoodMs = 0;
	mrpt::bayes::CParticleFilter::TParticleFilterStats stats;
	m_pf.executeOn(*m_pdf, &actions, &sf, &stats);
	out.timeFilterMs = msSince(t0);
	out.timeLikelihoodMs = m_pdf->likelihoodMs;
	out.essBeforeResample = stats.ESS_beforeResample;

	computeEstimate(out);
	if (fix)
	{
		const double dx = out.pose.x - fix->x, dy = out.pose.y - fix->y;
		out.gpsResidual = std::hypot(dx, dy);
		const double sigma = m_options.fixSigma(scan->gpsSigma);
		m_residuals.push_back({timeS, (dx * dx + dy * dy) / (sigma * sigma), -dx, -dy});
		out.corridorSwitch = maybeSwitchCorridor(timeS, *scan, *fix, out.pose);
		if (out.corridorSwitch) computeEstimate(out);
		else
		{
			out.reseeded = maybeReseed(timeS, *scan, *fix);
			if (out.reseeded) computeEstimate(out);
		}
	}
	injectCorridorShadows();
	out.atEstimate = {};
	m_map->evaluate(*scan, mrpt::poses::CPose2D(out.pose), &out.atEstimate);
	out.initialised = true;
	out.headingAligned = alignedNow;
	return out;
}
}  // namespace spf

