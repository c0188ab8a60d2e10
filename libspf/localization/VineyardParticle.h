#pragma once
// The state one particle carries: the robot's pose plus the two slowly varying errors the
// sensors really have, so that the filter estimates them instead of fighting them:
// - the odometry's rotation scale (skid-steer robots over- or under-report heading change
//   in turns; a 1.2x over-rotation is a bias that no zero-mean noise absorbs);
// - the mean of the GPS bias (a Gauss-Markov process, Rao-Blackwellised: its covariance is
//   the same for every particle and lives in GpsBiasModel, only the mean is per particle).

#include <cstdint>

namespace spf
{
constexpr std::uint32_t kNoLineage = 0xFFFFFFFFu;

struct VineyardParticle
{
	double x = 0, y = 0, phi = 0;  //!< robot pose in the map frame [m, m, rad]
	double rotationScale = 1;  //!< true heading change / odometry heading change
	double translationScale = 1;  //!< true distance / odometry distance
	double biasX = 0, biasY = 0;  //!< mean of the GPS bias given this particle's past [m]
	/** Scan log-evidence of this particle's recent past shifted one vine spacing on (+) / back
	 * (-) along the rows against the past itself, with the bias mean's memory (AliasingHypotheses):
	 * what a copy shifted that way claims about its past, and pays for. */
	double alongEvidenceOn = 0, alongEvidenceBack = 0;
	// Bookkeeping for the smoother (ParticleGenealogy), not part of the state:
	std::uint32_t lineage = kNoLineage;	 //!< the node of this particle's last recorded pose
	double pastShiftX = 0, pastShiftY = 0;	//!< shift a hypothesis move gave it since then [m]
};
}  // namespace spf
