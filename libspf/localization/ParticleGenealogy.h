#pragma once
// Smoothing for recorded data from the filter's own ancestry (Kitagawa's filter-smoother):
// every step records each particle's pose and the node of the previous step it descends from
// (resampling and hypothesis copies carry the link, as a copy of a particle is a copy of its
// past). At the end the final weights flow back along the links, so that a pose weighs what
// its surviving descendants weigh: a mode that later observations eliminated — the wrong vine
// along a row, contradicted at the row end — drops out of the estimate of every earlier instant.
//
// A hypothesis copy (one vine along, or the whole set one row over) claims that its source's
// past was off by the shift: it explains the recent fixes with its GPS bias moved by the shift,
// and it has paid for what the recent scans saw of that shifted past (AliasingHypotheses). So
// its whole recorded past is shifted too: if the copy is right, its source was one vine off
// all along. Nodes no particle descends from any more are dropped as the recording goes on
// (the ancestry coalesces), so memory grows with the length of the recording only slowly.

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "libspf/localization/VineyardParticle.h"

namespace spf
{
/** Mean and covariance (x, y, heading) of the pose at one instant. */
struct PoseGaussian
{
	double t = 0;
	mrpt::math::TPose2D pose;
	mrpt::math::CMatrixDouble33 cov;
};

class ParticleGenealogy
{
   public:
	/** Records the particles' poses as the nodes of the step at `timeS`, links each particle
	 * to its node and clears its pending past shift. `track`: where the filter's estimate
	 * stood at this step (default: the particles' mean position). */
	void record(double timeS, std::vector<VineyardParticle>& particles,
		std::optional<mrpt::math::TPoint2D> track = std::nullopt);

	/** The whole set was moved by `shift` after the last recorded step, because its track had
	 * been off since `sinceS`: every recorded step from then on is shifted in the smoothed
	 * trajectory (all particles moved, so all their ancestors with them). Before `sinceS` the
	 * track was right, so an ancestor recorded then one shift short of it (a minority of the set
	 * that was off while the estimate was not) is moved onto it. */
	void shiftPastSince(double sinceS, const mrpt::math::TPoint2D& shift);
	/** The whole set was turned round through `centre` (p -> 2 centre - p, heading + pi) after
	 * the last recorded step, because its track had been driven the wrong way since `sinceS`:
	 * every recorded step from then on is reflected in the smoothed trajectory. */
	void reflectPastSince(double sinceS, const mrpt::math::TPoint2D& centre);

	/** Every recorded step's weighted mean and covariance, each node weighted by the final
	 * weights of its descendants among `finalParticles` (those last recorded). */
	std::vector<PoseGaussian> smooth(
		const std::vector<VineyardParticle>& finalParticles, const std::vector<double>& finalLogWeights) const;

	std::size_t steps() const { return m_stepTimes.size(); }
	std::size_t nodes() const { return m_nodes.size(); }
	double megabytes() const;

   private:
	struct Node
	{
		float x, y, phi;  // float: well below a millimetre within kilometres, half the memory
		std::uint32_t parent;
		float shiftX, shiftY;  // the shift the particle's past took before this node was recorded
	};
	/** What the final weights say about a node: the weight of its descendants W, and the first
	 * and second moments of the offsets they see its pose through (S = sum w o, Q = sum w o o^T). */
	struct Descendants
	{
		double W = 0;
		double Sx = 0, Sy = 0;
		double Qxx = 0, Qxy = 0, Qyy = 0;
	};
	PoseGaussian summarise(std::size_t step, std::uint32_t begin, std::uint32_t end, const std::vector<Descendants>& d) const;
	/** One past the last node of step `k`. */
	std::uint32_t stepEnd(std::size_t k) const
	{
		return k + 1 < m_stepBegin.size() ? m_stepBegin[k + 1] : static_cast<std::uint32_t>(m_nodes.size());
	}
	/** Keeps only the nodes some particle descends from, renumbering links and particles. */
	void dropExtinctLineages(std::vector<VineyardParticle>& particles);

	std::vector<Node> m_nodes;
	std::vector<std::uint32_t> m_stepBegin;	 //!< index of each step's first node
	std::vector<double> m_stepTimes;
	std::vector<mrpt::math::TPoint2D> m_stepTracks;	 //!< the filter's estimate at each step
	/** A move of the whole set, applied to the recorded steps from `sinceS` to `lastStep`: a
	 * translation by `vector`, or a point reflection through it. */
	struct PastMove
	{
		double sinceS;
		std::size_t lastStep;
		bool reflection;
		mrpt::math::TPoint2D vector;
	};
	std::vector<PastMove> m_pastMoves;  // in the order they were made
	std::size_t m_nodesAfterDrop = 0;
	// scratch for dropExtinctLineages
	std::vector<std::uint32_t> m_newIndex;
};
}  // namespace spf
