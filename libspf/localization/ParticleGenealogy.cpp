#include "libspf/localization/ParticleGenealogy.h"

#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>

#include "libspf/core/Error.h"

namespace spf
{

void ParticleGenealogy::record(
	double timeS, std::vector<VineyardParticle>& particles, std::optional<mrpt::math::TPoint2D> track)
{
	if (m_nodes.size() + particles.size() >= kNoLineage) throw Error("smoother: too many particles to keep their ancestry");
	if (!track)
	{
		mrpt::math::TPoint2D mean(0, 0);
		for (const auto& p : particles) mean.x += p.x, mean.y += p.y;
		const double n = std::max<double>(1, static_cast<double>(particles.size()));
		track = mrpt::math::TPoint2D(mean.x / n, mean.y / n);
	}
	m_stepBegin.push_back(static_cast<std::uint32_t>(m_nodes.size()));
	m_stepTimes.push_back(timeS);
	m_stepTracks.push_back(*track);
	for (auto& p : particles)
	{
		const auto self = static_cast<std::uint32_t>(m_nodes.size());
		m_nodes.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.phi), p.lineage,
			static_cast<float>(p.pastShiftX), static_cast<float>(p.pastShiftY)});
		p.lineage = self;
		p.pastShiftX = p.pastShiftY = 0;
	}
	// Amortised: the ancestry is pruned when it has doubled since the last time.
	if (m_nodes.size() > 2 * m_nodesAfterDrop + 64 * particles.size()) dropExtinctLineages(particles);
}

void ParticleGenealogy::dropExtinctLineages(std::vector<VineyardParticle>& particles)
{
	constexpr std::uint32_t kDead = kNoLineage;
	m_newIndex.assign(m_nodes.size(), kDead);
	// Mark: every ancestor of a living particle (a walk stops at a node already marked).
	for (const auto& p : particles)
		for (std::uint32_t n = p.lineage; n != kNoLineage && m_newIndex[n] == kDead; n = m_nodes[n].parent)
			m_newIndex[n] = 0;
	// Compact in order (parents stay before children), step by step.
	std::uint32_t kept = 0;
	std::size_t step = 0;
	for (std::uint32_t n = 0; n < m_nodes.size(); ++n)
	{
		while (step < m_stepBegin.size() && m_stepBegin[step] == n) m_stepBegin[step++] = kept;
		if (m_newIndex[n] == kDead) continue;
		m_newIndex[n] = kept;
		Node node = m_nodes[n];
		if (node.parent != kNoLineage) node.parent = m_newIndex[node.parent];
		m_nodes[kept++] = node;
	}
	for (; step < m_stepBegin.size(); ++step) m_stepBegin[step] = kept;
	m_nodes.resize(kept);
	for (auto& p : particles)
		if (p.lineage != kNoLineage) p.lineage = m_newIndex[p.lineage];
	m_nodesAfterDrop = kept;
}

void ParticleGenealogy::shiftPastSince(double sinceS, const mrpt::math::TPoint2D& shift)
{
	if (m_stepTimes.empty()) return;
	// Nodes and tracks are recorded in their own time's frame: where an earlier turn of the
	// set reflected a step, the shift there is the other way.
	std::vector<double> sign(m_stepTimes.size(), 1.0);
	for (const auto& m : m_pastMoves)
		if (m.reflection)
			for (std::size_t k = m.lastStep + 1; k-- > 0 && m_stepTimes[k] >= m.sinceS;) sign[k] = -sign[k];
	m_pastMoves.push_back({sinceS, m_stepTimes.size() - 1, false, shift});
	for (std::size_t k = 0; k < m_stepTimes.size() && m_stepTimes[k] < sinceS; ++k)
	{
		const auto& e = m_stepTracks[k];
		const mrpt::math::TPoint2D s(sign[k] * shift.x, sign[k] * shift.y);
		const std::uint32_t begin = m_stepBegin[k];
		const std::uint32_t end = stepEnd(k);
		for (std::uint32_t n = begin; n < end; ++n)
		{
			auto& node = m_nodes[n];
			const double ox = node.x - e.x, oy = node.y - e.y;
			// nearer to the track moved back by the shift than to the track itself
			const double offTrack = ox * ox + oy * oy;
			const double bx = ox + s.x, by = oy + s.y;
			if (bx * bx + by * by < offTrack) node.x += static_cast<float>(s.x), node.y += static_cast<float>(s.y);
		}
	}
}

void ParticleGenealogy::reflectPastSince(double sinceS, const mrpt::math::TPoint2D& centre)
{
	if (m_stepTimes.empty()) return;
	m_pastMoves.push_back({sinceS, m_stepTimes.size() - 1, true, centre});
}

double ParticleGenealogy::megabytes() const
{
	const double bytes = double(m_nodes.capacity() * sizeof(Node) + m_stepBegin.capacity() * sizeof(std::uint32_t) +
		m_stepTimes.capacity() * sizeof(double) + m_stepTracks.capacity() * sizeof(mrpt::math::TPoint2D) + m_newIndex.capacity() * sizeof(std::uint32_t));
	return bytes / (1024.0 * 1024.0);
}

std::vector<PoseGaussian> ParticleGenealogy::smooth(
	const std::vector<VineyardParticle>& finalParticles, const std::vector<double>& finalLogWeights) const
{
	if (finalParticles.size() != finalLogWeights.size()) throw Error("smoother: particles and weights differ in number");
	std::vector<Descendants> d(m_nodes.size());
	const double maxW = finalLogWeights.empty() ? 0.0 : *std::max_element(finalLogWeights.begin(), finalLogWeights.end());
	for (std::size_t i = 0; i < finalParticles.size(); ++i)
	{
		const auto n = finalParticles[i].lineage;
		if (n == kNoLineage || n >= m_nodes.size()) throw Error("smoother: a particle outside the recorded ancestry");
		d[n].W += std::exp(finalLogWeights[i] - maxW);
	}
	// Parents are recorded in the step before their children: one backward sweep over the
	// steps hands everything down. A shift s recorded with a node (taken between the two steps)
	// moves the parent and everything before it, so an offset o a descendant sees a node
	// through becomes o + s at its parent.
	// Offsets are seen in the frame of the latest moves, nodes are recorded in the frame of their
	// time. A reflection negates offsets (its linear part is -1): on entering the steps it
	// reflected (going back in time) the offsets handed down are negated, and again on leaving.
	std::vector<char> negateAt(m_stepTimes.size(), 0);
	for (const auto& m : m_pastMoves)
	{
		if (!m.reflection) continue;
		negateAt[m.lastStep] ^= 1;
		std::size_t first = m.lastStep;
		while (first > 0 && m_stepTimes[first - 1] >= m.sinceS) --first;
		if (first > 0) negateAt[first - 1] ^= 1;
	}
	std::vector<PoseGaussian> out(m_stepTimes.size());
	for (std::size_t k = m_stepTimes.size(); k-- > 0;)
	{
		const std::uint32_t begin = m_stepBegin[k];
		const std::uint32_t end = stepEnd(k);
		if (negateAt[k])
			for (std::uint32_t n = begin; n < end; ++n) d[n].Sx = -d[n].Sx, d[n].Sy = -d[n].Sy;
		out[k] = summarise(k, begin, end, d);
		if (k == 0) continue;
		for (std::uint32_t n = begin; n < end; ++n)
		{
			const auto& node = m_nodes[n];
			const auto& c = d[n];
			if (c.W <= 0 || node.parent == kNoLineage) continue;
			auto& a = d[node.parent];
			const double sx = node.shiftX, sy = node.shiftY;
			a.W += c.W;
			a.Sx += c.Sx + c.W * sx;
			a.Sy += c.Sy + c.W * sy;
			a.Qxx += c.Qxx + 2 * c.Sx * sx + c.W * sx * sx;
			a.Qyy += c.Qyy + 2 * c.Sy * sy + c.W * sy * sy;
			a.Qxy += c.Qxy + c.Sx * sy + c.Sy * sx + c.W * sx * sy;
		}
	}
	for (const auto& m : m_pastMoves)
		for (std::size_t k = m.lastStep + 1; k-- > 0 && m_stepTimes[k] >= m.sinceS;)
		{
			auto& g = out[k];
			if (!m.reflection)
			{
				g.pose.x += m.vector.x, g.pose.y += m.vector.y;
				continue;
			}
			g.pose.x = 2 * m.vector.x - g.pose.x, g.pose.y = 2 * m.vector.y - g.pose.y;
			g.pose.phi = mrpt::math::wrapToPi(g.pose.phi + M_PI);
			for (int r = 0; r < 2; ++r) g.cov(r, 2) = g.cov(2, r) = -g.cov(r, 2);
		}
	return out;
}

PoseGaussian ParticleGenealogy::summarise(
	std::size_t step, std::uint32_t begin, std::uint32_t end, const std::vector<Descendants>& d) const
{
	double sw = 0, sx = 0, sy = 0, ss = 0, sc = 0, sxx = 0, sxy = 0, syy = 0;
	for (std::uint32_t n = begin; n < end; ++n)
	{
		const auto& c = d[n];
		if (c.W <= 0) continue;
		const double x = m_nodes[n].x, y = m_nodes[n].y, phi = m_nodes[n].phi;
		sw += c.W;
		sx += c.W * x + c.Sx;
		sy += c.W * y + c.Sy;
		ss += c.W * std::sin(phi);
		sc += c.W * std::cos(phi);
		sxx += c.W * x * x + 2 * x * c.Sx + c.Qxx;
		syy += c.W * y * y + 2 * y * c.Sy + c.Qyy;
		sxy += c.W * x * y + x * c.Sy + y * c.Sx + c.Qxy;
	}
	if (!(sw > 0)) throw Error("smoother: a step none of the final particles descends from");
	PoseGaussian g;
	g.t = m_stepTimes[step];
	g.pose = {sx / sw, sy / sw, std::atan2(ss, sc)};
	double spp = 0, sxp = 0, syp = 0, sp = 0;
	for (std::uint32_t n = begin; n < end; ++n)
	{
		const auto& c = d[n];
		if (c.W <= 0) continue;
		const double dp = mrpt::math::wrapToPi(m_nodes[n].phi - g.pose.phi);
		sp += c.W * dp;
		spp += c.W * dp * dp;
		sxp += (c.W * m_nodes[n].x + c.Sx) * dp;
		syp += (c.W * m_nodes[n].y + c.Sy) * dp;
	}
	g.cov(0, 0) = std::max(0.0, sxx / sw - g.pose.x * g.pose.x);
	g.cov(1, 1) = std::max(0.0, syy / sw - g.pose.y * g.pose.y);
	g.cov(0, 1) = g.cov(1, 0) = sxy / sw - g.pose.x * g.pose.y;
	g.cov(2, 2) = spp / sw;
	g.cov(0, 2) = g.cov(2, 0) = sxp / sw - g.pose.x * sp / sw;
	g.cov(1, 2) = g.cov(2, 1) = syp / sw - g.pose.y * sp / sw;
	return g;
}
}  // namespace spf
