#include "libspf/localization/AliasingHypotheses.h"

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"
#include "libspf/geometry/VineyardLayout.h"
#include "libspf/localization/GpsBiasModel.h"

namespace spf
{
namespace
{
double medianOf(std::vector<double> v)
{
	std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
	return v[v.size() / 2];
}

// What VineyardLayout needs: at least two rows, each with two distinct landmarks.
bool hasRowStructure(const MapGeometry& map)
{
	std::map<int, std::set<std::pair<double, double>>> points;
	for (const auto& l : map.landmarks) points[l.row].insert({l.x, l.y});
	if (points.size() < 2) return false;
	for (const auto& [row, pts] : points)
		if (pts.size() < 2) return false;
	return true;
}
}  // namespace

void THypothesisOptions::validate() const
{
	OptionCheck("hypotheses")(fraction, NumericRange::closed(0, 0.5), "fraction must be in [0, 0.5]");
}

void THypothesisOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section)
{
	fraction = readNumber(source, section, "fraction", fraction);
	across_rows = readBoolean(source, section, "across_rows", across_rows);
	reversal = readBoolean(source, section, "reversal", reversal);
	validate();
}

void THypothesisOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(fraction, "share of the particles replaced by copies one vine along per step");
	MRPT_SAVE_CONFIG_VAR_COMMENT(across_rows, "move the set one row over on decisive GPS evidence");
	MRPT_SAVE_CONFIG_VAR_COMMENT(reversal, "turn the set round on decisive GPS evidence");
}

AliasingShifts aliasingShiftsOf(const MapGeometry& map)
{
	AliasingShifts s;
	if (!hasRowStructure(map)) return s;
	const VineyardLayout layout(map);
	const auto& rows = layout.rows();
	std::vector<double> spacing;
	Eigen::Vector2d normal = Eigen::Vector2d::Zero();
	for (std::size_t k = 0; k + 1 < rows.size(); ++k)
	{
		spacing.push_back((rows[k + 1].centre - rows[k].centre).dot(rows[k].normal));
		normal += rows[k].normal;
	}
	normal.normalize();
	const double across = medianOf(spacing);
	s.acrossRows = mrpt::math::TPoint2D(across * normal.x(), across * normal.y());
	std::vector<double> gaps;
	const auto& lms = map.landmarks;
	for (std::size_t i = 0; i + 1 < lms.size(); ++i)
		if (lms[i].row == lms[i + 1].row) gaps.push_back(std::hypot(lms[i + 1].x - lms[i].x, lms[i + 1].y - lms[i].y));
	if (!gaps.empty())
	{
		const double along = medianOf(gaps);
		s.alongRows = mrpt::math::TPoint2D(-along * normal.y(), along * normal.x());
	}
	return s;
}

AliasingHypotheses::AliasingHypotheses(const THypothesisOptions& options, const AliasingShifts& shifts) : m_opt(options)
{
	m_opt.validate();
	if (!shifts.alongRows) return;
	const auto& step = *shifts.alongRows;
	m_shifts = {step, {-step.x, -step.y}};
	for (int k = 0; k < kScoredModes; ++k)
	{
		const double vines = k - kTrackMode;
		m_scoredTranslations[std::size_t(k)] = {vines * step.x, vines * step.y};
	}
}

std::size_t AliasingHypotheses::inject(std::vector<VineyardParticle>& parts, std::vector<double>& logW,
	double biasMeanVariance, mrpt::random::CRandomGenerator& rng)
{
	if (m_shifts.empty() || m_opt.fraction <= 0) return 0;
	const std::size_t n = parts.size();
	const std::size_t k = static_cast<std::size_t>(std::floor(m_opt.fraction * static_cast<double>(n)));
	if (k == 0 || k >= n) return 0;
	// The k least likely particles are replaced...
	m_order.resize(n);
	std::iota(m_order.begin(), m_order.end(), 0);
	std::nth_element(m_order.begin(), m_order.begin() + k, m_order.end(),
		[&](std::size_t a, std::size_t b) { return logW[a] < logW[b]; });
	m_replaced.assign(n, 0);
	for (std::size_t j = 0; j < k; ++j) m_replaced[m_order[j]] = 1;
	// ... by copies of the others, drawn by weight.
	const double maxW = *std::max_element(logW.begin(), logW.end());
	m_cdf.resize(n);
	double acc = 0;
	for (std::size_t i = 0; i < n; ++i) m_cdf[i] = (acc += m_replaced[i] ? 0.0 : std::exp(logW[i] - maxW));
	const bool priced = biasMeanVariance > 0;
	for (std::size_t j = 0; j < k; ++j)
	{
		const std::size_t dst = m_order[j];
		const std::size_t src = std::min(n - 1,
			static_cast<std::size_t>(std::upper_bound(m_cdf.begin(), m_cdf.end(), rng.drawUniform(0.0, acc)) - m_cdf.begin()));
		const bool on = rng.drawUniform32bit() % m_shifts.size() == 0;
		const auto& shift = m_shifts[on ? 0 : 1];
		VineyardParticle p = parts[src];
		p.x += shift.x;
		p.y += shift.y;
		p.pastShiftX += shift.x;  // the copy's claim: its source's past was off by the shift
		p.pastShiftY += shift.y;
		// What the recent scans say of the claimed past. Seen from the copy, its source's past
		// is the shift back; a second shift the same way has not been scored.
		double lw = logW[src] + (on ? p.alongEvidenceOn : p.alongEvidenceBack);
		if (on) p.alongEvidenceBack = -p.alongEvidenceOn, p.alongEvidenceOn = 0;
		else p.alongEvidenceOn = -p.alongEvidenceBack, p.alongEvidenceBack = 0;
		if (priced)
		{
			// The copy explains the same fixes: its bias moves the other way.
			const double b2 = p.biasX * p.biasX + p.biasY * p.biasY;
			p.biasX -= shift.x;
			p.biasY -= shift.y;
			const double c2 = p.biasX * p.biasX + p.biasY * p.biasY;
			lw += 0.5 * (b2 - c2) / biasMeanVariance;
		}
		parts[dst] = p;
		logW[dst] = lw;
	}
	return k;
}

void AliasingHypotheses::addShiftEvidence(std::vector<VineyardParticle>& parts, const mrpt::math::TPoint2D& track,
	const ModeScores& scores, const std::vector<double>& scanWeight, double decay) const
{
	if (!makesCopies()) return;
	const auto& s = m_shifts[0];
	const double s2 = s.x * s.x + s.y * s.y;
	for (std::size_t i = 0; i < parts.size(); ++i)
	{
		auto& p = parts[i];
		const double k = std::round(((p.x - track.x) * s.x + (p.y - track.y) * s.y) / s2);
		const int mode = kTrackMode + static_cast<int>(std::clamp(k, -1.0, 1.0));
		const double own = scores[std::size_t(mode)];
		p.alongEvidenceOn = decay * p.alongEvidenceOn + scanWeight[i] * (scores[std::size_t(mode + 1)] - own);
		p.alongEvidenceBack = decay * p.alongEvidenceBack + scanWeight[i] * (scores[std::size_t(mode - 1)] - own);
	}
}

AcrossRowEvidence::AcrossRowEvidence(const THypothesisOptions& options, const AliasingShifts& shifts)
	: m_enabled(options.across_rows && shifts.acrossRows.has_value())
{
	if (m_enabled) m_step = *shifts.acrossRows;
	reset();
}

void AcrossRowEvidence::reset(const mrpt::math::TPoint2D& trackBias)
{
	m_bias.fill(trackBias);
	m_logEvidence.fill(0);
	m_scanLogOdds.fill(0);
	m_lowestOdds.fill(0);
	m_lowestOddsTime.fill(-std::numeric_limits<double>::infinity());
}

void AcrossRowEvidence::scoreFix(double timeS, const mrpt::math::TPoint2D& e, const mrpt::math::TPoint2D& fix,
	double S, double decay, double P, double outlierSigmas)
{
	if (!m_enabled) return;
	m_lastTime = timeS;
	const double sign[3] = {0, -1, 1};
	for (std::size_t k = 0; k < 3; ++k)
	{
		auto& b = m_bias[k];
		b.x *= decay, b.y *= decay;
		const double rx = fix.x - e.x - sign[k] * m_step.x - b.x, ry = fix.y - e.y - sign[k] * m_step.y - b.y;
		const double z2 = (rx * rx + ry * ry) / S;
		m_logEvidence[k] += GpsBiasModel::trackLogLikelihood(z2, outlierSigmas);
		if (z2 <= outlierSigmas * outlierSigmas) b.x += P / S * rx, b.y += P / S * ry;
	}
	for (std::size_t k = 1; k < 3; ++k)
		if (const double odds = m_logEvidence[k] - m_logEvidence[0]; odds < m_lowestOdds[k])
			m_lowestOdds[k] = odds, m_lowestOddsTime[k] = timeS;
}

void AcrossRowEvidence::scoreScan(const std::array<double, 3>& scores, double scanWeight, double decay)
{
	if (!m_enabled) return;
	for (std::size_t k = 1; k < 3; ++k) m_scanLogOdds[k] = decay * m_scanLogOdds[k] + scanWeight * (scores[k] - scores[0]);
}

AcrossRowEvidence::ShiftPosterior AcrossRowEvidence::shiftPosterior() const
{
	ShiftPosterior post;
	if (!m_enabled) return post;
	// index 0: no shift, 1: one row back (-1), 2: one row on (+1)
	std::array<double, 3> odds{};
	for (std::size_t k = 1; k < 3; ++k) odds[k] = m_logEvidence[k] - m_logEvidence[0] + m_scanLogOdds[k];
	const double top = *std::max_element(odds.begin(), odds.end());
	const double w0 = std::exp(odds[0] - top), wBack = std::exp(odds[1] - top), wOn = std::exp(odds[2] - top),
				 sum = w0 + wBack + wOn;
	const double k = (wOn - wBack) / sum, k2 = (wOn + wBack) / sum;	// E[k], E[k^2], k in {-1, 0, 1}
	const double var = k2 - k * k;
	post.mean = {k * m_step.x, k * m_step.y};
	post.varXX = var * m_step.x * m_step.x, post.varXY = var * m_step.x * m_step.y, post.varYY = var * m_step.y * m_step.y;
	return post;
}

std::optional<AcrossRowEvidence::Move> AcrossRowEvidence::decisiveMove()
{
	if (!m_enabled) return std::nullopt;
	const std::size_t best = m_logEvidence[1] > m_logEvidence[2] ? 1 : 2;
	if (m_logEvidence[best] - m_logEvidence[0] < kDecisiveLogOdds) return std::nullopt;
	const double sign = best == 1 ? -1 : 1;
	const Move move{{sign * m_step.x, sign * m_step.y}, {m_bias[best].x - m_bias[0].x, m_bias[best].y - m_bias[0].y},
		m_lowestOddsTime[best]};
	// Re-centre: the winner is the track; the old track is the shift back; the shift further
	// on is unexplored and starts where the old track stood, with its bias moved by the shift.
	const std::size_t back = best == 1 ? 2 : 1;
	const double ref = m_logEvidence[best];
	const std::array<mrpt::math::TPoint2D, 3> oldBias = m_bias;
	const std::array<double, 3> oldEv = m_logEvidence;
	m_bias[0] = oldBias[best];
	m_logEvidence[0] = 0;
	m_bias[back] = oldBias[0];
	m_logEvidence[back] = oldEv[0] - ref;
	m_bias[best] = {oldBias[best].x - move.shift.x, oldBias[best].y - move.shift.y};
	m_logEvidence[best] = oldEv[0] - ref;
	// The scans said nothing yet of the shift further on.
	m_scanLogOdds[back] = -m_scanLogOdds[best];
	m_scanLogOdds[best] = 0;
	// Both shifts start from here: a later move's changepoint is not before this one.
	for (std::size_t k = 1; k < 3; ++k) m_lowestOdds[k] = m_logEvidence[k], m_lowestOddsTime[k] = m_lastTime;
	return move;
}
}  // namespace spf
