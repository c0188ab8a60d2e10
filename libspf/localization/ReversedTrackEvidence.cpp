#include "libspf/localization/ReversedTrackEvidence.h"

#include "libspf/localization/GpsBiasModel.h"

namespace spf
{
ReversedTrackEvidence::ReversedTrackEvidence(bool enabled, double windowS) : m_enabled(enabled), m_windowS(windowS)
{
}

void ReversedTrackEvidence::reset(const mrpt::math::TPoint2D& trackBias)
{
	m_trackBias = trackBias;
	m_window.clear();
	m_logOdds = 0;
	m_reversedBias = trackBias;
}

void ReversedTrackEvidence::scoreFix(double timeS, const mrpt::math::TPoint2D& e, const mrpt::math::TPoint2D& fix,
	double S, double decay, double P, double outlierSigmas)
{
	if (!m_enabled) return;
	const double k2 = outlierSigmas * outlierSigmas;
	// The track's own bias filter runs over the whole recording, as the particles' do.
	m_trackBias.x *= decay, m_trackBias.y *= decay;
	Fix f{timeS, e, fix, S, decay, P, m_trackBias, 0};
	const double rx = fix.x - e.x - m_trackBias.x, ry = fix.y - e.y - m_trackBias.y;
	const double z2 = (rx * rx + ry * ry) / S;
	f.trackLogLikelihood = GpsBiasModel::robustLogLikelihood(z2);
	if (z2 <= k2) m_trackBias.x += P / S * rx, m_trackBias.y += P / S * ry;
	m_window.push_back(f);
	while (m_window.size() > 1 && m_window.front().t < timeS - m_windowS) m_window.pop_front();

	// The reversed track over the window: reflected through the window's first estimate, where
	// the two coincide, so its bias filter starts from the track's there. About 100 fixes a
	// window (3.4 Hz, 30 s): recomputing it is cheaper than anything incremental.
	const auto& first = m_window.front();
	const mrpt::math::TPoint2D c = first.estimate;
	mrpt::math::TPoint2D b = first.trackBiasBefore;
	double odds = 0;
	bool firstFix = true;
	for (const auto& w : m_window)
	{
		if (!firstFix) b.x *= w.decay, b.y *= w.decay;
		firstFix = false;
		const double qx = 2 * c.x - w.estimate.x, qy = 2 * c.y - w.estimate.y;
		const double ax = w.fix.x - qx - b.x, ay = w.fix.y - qy - b.y;
		const double a2 = (ax * ax + ay * ay) / w.S;
		odds += GpsBiasModel::robustLogLikelihood(a2) - w.trackLogLikelihood;
		if (a2 <= k2) b.x += w.P / w.S * ax, b.y += w.P / w.S * ay;
	}
	m_logOdds = odds;
	m_reversedBias = b;
}

std::optional<ReversedTrackEvidence::Reversal> ReversedTrackEvidence::decisiveReversal()
{
	if (!m_enabled || m_window.empty() || m_logOdds < kDecisiveLogOdds) return std::nullopt;
	const auto& c = m_window.front().estimate;
	Reversal r{c, {m_reversedBias.x - m_trackBias.x, m_reversedBias.y - m_trackBias.y}, m_window.front().t,
		m_window.front().trackBiasBefore, {}};
	r.fixes.reserve(m_window.size());
	for (const auto& w : m_window)
		r.fixes.push_back({w.t, {2 * c.x - w.estimate.x, 2 * c.y - w.estimate.y}, w.fix, w.S, w.decay, w.P});
	// The turned track is the track now; the evidence for turning it again starts afresh.
	reset(m_reversedBias);
	return r;
}
}  // namespace spf
