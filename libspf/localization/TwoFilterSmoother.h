#pragma once
// Smoothing for recorded data: the recording is filtered forwards and, independently,
// backwards (the same filter fed the frames in reverse order: odometry increments invert
// themselves and the GPS bias process is time-reversible); at every instant the two
// Gaussian summaries of the position are fused by their information (two-filter smoother
// with Gaussian marginals). Later observations thus reach earlier poses: a row end seen at
// the end of a row fixes the along-row offset of the whole row.
// Where the two disagree beyond `gate_sigmas` (one of them in another corridor) the one
// with the smaller uncertainty is kept rather than averaging two modes into neither.

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPose2D.h>

#include <vector>

namespace spf
{
struct PoseGaussian
{
	double t = 0;
	mrpt::math::TPose2D pose;
	mrpt::math::CMatrixDouble33 cov;  //!< (x, y, phi)
};

struct TSmootherOptions
{
	double gate_sigmas = 3.0;  //!< Mahalanobis distance beyond which the two passes are not fused
	double min_position_sigma = 0.02;  //!< [m] floor on each pass's position std. dev.
	double min_heading_sigma_deg = 0.5;	 //!< [deg] floor on each pass's heading std. dev.
};

/** `forward` and `backward` hold the same instants in the same (forward) order. */
std::vector<PoseGaussian> fuseTwoFilter(
	const std::vector<PoseGaussian>& forward, const std::vector<PoseGaussian>& backward, const TSmootherOptions& options);
}  // namespace spf
