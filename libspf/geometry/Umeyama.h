#pragma once
// Least-squares similarity (rotation, translation, optional scale) between two registered point
// sets (Umeyama 1991), with the reflection fix, as evo 1.38.1's `-a` / `-s` compute it.
// Also a planar (2D) version for SE(2) alignment of ground-vehicle trajectories.

#include <Eigen/Core>

namespace spf
{
/** y ≈ scale * R * x + t */
template <int D>
struct SimilarityTransform
{
	Eigen::Matrix<double, D, D> R = Eigen::Matrix<double, D, D>::Identity();
	Eigen::Matrix<double, D, 1> t = Eigen::Matrix<double, D, 1>::Zero();
	double scale = 1.0;

	Eigen::Matrix<double, D, 1> apply(const Eigen::Matrix<double, D, 1>& p) const { return scale * (R * p) + t; }
};
using Sim3 = SimilarityTransform<3>;
using Sim2 = SimilarityTransform<2>;

/** Umeyama alignment of the columns of `x` (the estimate) onto those of `y` (the reference).
 * Sigma = (1/n) sum (y - mean_y)(x - mean_x)^T = U D V^T; S = I, S[m,m] = -1 if
 * det(U) det(V) < 0; R = U S V^T; scale = trace(D S) / sigma_x^2 (1 without `withScale`);
 * t = mean_y - scale R mean_x. Throws spf::Error if the sizes differ, there are no points, or
 * fewer than D-1 singular values exceed machine epsilon (degenerate, e.g. all points equal). */
Sim3 umeyamaAlignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y, bool withScale);
Sim2 umeyamaAlignment2D(const Eigen::Matrix2Xd& x, const Eigen::Matrix2Xd& y, bool withScale);
}  // namespace spf
