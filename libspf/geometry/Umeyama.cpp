#include "libspf/geometry/Umeyama.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <limits>
#include <string>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
template <int D>
SimilarityTransform<D> umeyama(
	const Eigen::Matrix<double, D, Eigen::Dynamic>& x, const Eigen::Matrix<double, D, Eigen::Dynamic>& y,
	bool withScale)
{
	using Mat = Eigen::Matrix<double, D, D>;
	using Vec = Eigen::Matrix<double, D, 1>;
	if (x.cols() != y.cols())
		throw Error(
			"Umeyama alignment: point sets differ in size (" + std::to_string(x.cols()) + " vs " +
			std::to_string(y.cols()) + ")");
	const auto n = x.cols();
	if (n == 0) throw Error("Umeyama alignment: no points");

	const Vec meanX = x.rowwise().mean();
	const Vec meanY = y.rowwise().mean();
	const auto xc = x.colwise() - meanX;
	const auto yc = y.colwise() - meanY;
	const double sigmaX = xc.squaredNorm() / static_cast<double>(n);
	const Mat cov = (yc * xc.transpose()) / static_cast<double>(n);

	Eigen::JacobiSVD<Mat> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
	const Vec d = svd.singularValues();
	int nonZero = 0;
	for (int i = 0; i < D; ++i)
		if (d[i] > std::numeric_limits<double>::epsilon()) ++nonZero;
	if (nonZero < D - 1)
		throw Error("Umeyama alignment: degenerate covariance rank (points collinear or coincident)");

	Mat S = Mat::Identity();
	if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(D - 1, D - 1) = -1;

	SimilarityTransform<D> T;
	T.R = svd.matrixU() * S * svd.matrixV().transpose();
	T.scale = withScale ? (d.asDiagonal() * S).trace() / sigmaX : 1.0;
	T.t = meanY - T.scale * (T.R * meanX);
	return T;
}
}  // namespace

Sim3 umeyamaAlignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y, bool withScale)
{
	return umeyama<3>(x, y, withScale);
}

Sim2 umeyamaAlignment2D(const Eigen::Matrix2Xd& x, const Eigen::Matrix2Xd& y, bool withScale)
{
	return umeyama<2>(x, y, withScale);
}
}  // namespace spf
