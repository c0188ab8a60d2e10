#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "libspf/core/Error.h"
#include "libspf/geometry/Umeyama.h"

using namespace spf;

namespace
{
Eigen::Matrix3Xd somePoints()
{
	Eigen::Matrix3Xd x(3, 5);
	x << 0, 1, 0, 0, 2,  //
		0, 0, 1, 0, 1,	//
		0, 0, 0, 1, 3;
	return x;
}
}  // namespace

TEST_CASE("Umeyama: a known rigid transform is recovered", "[eval]")
{
	const Eigen::Matrix3d R =
		(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
	const Eigen::Vector3d t(4, -2, 0.5);
	const Eigen::Matrix3Xd x = somePoints();
	const Eigen::Matrix3Xd y = (R * x).colwise() + t;
	const Sim3 T = umeyamaAlignment(x, y, false);
	CHECK((T.R - R).norm() < 1e-12);
	CHECK((T.t - t).norm() < 1e-12);
	CHECK(T.scale == 1.0);

	// With a scale: y = 2 R x + t.
	const Eigen::Matrix3Xd y2 = (2.0 * R * x).colwise() + t;
	const Sim3 S = umeyamaAlignment(x, y2, true);
	CHECK(S.scale == Approx(2.0).epsilon(1e-12));
	CHECK((S.R - R).norm() < 1e-12);
	CHECK((S.t - t).norm() < 1e-12);
	for (int i = 0; i < x.cols(); ++i) CHECK((S.apply(x.col(i)) - y2.col(i)).norm() < 1e-12);
}

TEST_CASE("Umeyama: a mirrored point set gives a proper rotation (reflection fix)", "[eval]")
{
	// x on the axes, y = x mirrored in z. Sigma = diag(1/3, 4/3, -3); the fix flips the
	// smallest singular direction (x): R = diag(-1, 1, -1), a rotation by pi about y.
	Eigen::Matrix3Xd x(3, 6);
	x << 1, -1, 0, 0, 0, 0,	 //
		0, 0, 2, -2, 0, 0,	//
		0, 0, 0, 0, 3, -3;
	const Eigen::Matrix3Xd y = Eigen::Vector3d(1, 1, -1).asDiagonal() * x;
	const Sim3 T = umeyamaAlignment(x, y, false);
	CHECK((T.R - Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix()).norm() < 1e-12);
	CHECK(T.R.determinant() == Approx(1.0));
	CHECK(T.t.norm() < 1e-12);
	// scale = trace(D S) / sigma_x^2 = (3 + 4/3 - 1/3) / (28/6) = 6/7
	CHECK(umeyamaAlignment(x, y, true).scale == Approx(6.0 / 7.0).epsilon(1e-12));
}

TEST_CASE("Umeyama: planar points, 2D version and the 3D one agree", "[eval]")
{
	Eigen::Matrix2Xd x(2, 4);
	x << 0, 3, 3, 0,  //
		0, 0, 1, 1;
	Eigen::Matrix2d R;
	R << 0, -1, 1, 0;  // +90 degrees
	const Eigen::Vector2d t(1, 2);
	const Eigen::Matrix2Xd y = (R * x).colwise() + t;
	const Sim2 T = umeyamaAlignment2D(x, y, false);
	CHECK((T.R - R).norm() < 1e-12);
	CHECK((T.t - t).norm() < 1e-12);

	Eigen::Matrix3Xd x3 = Eigen::Matrix3Xd::Zero(3, 4), y3 = Eigen::Matrix3Xd::Zero(3, 4);
	x3.topRows<2>() = x;
	y3.topRows<2>() = y;
	const Sim3 T3 = umeyamaAlignment(x3, y3, false);
	CHECK((T3.R.topLeftCorner<2, 2>() - R).norm() < 1e-12);
	CHECK(T3.R(2, 2) == Approx(1.0));
}

TEST_CASE("Umeyama: degenerate and mismatched inputs are errors", "[eval]")
{
	const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 4);
	CHECK_THROWS_AS(umeyamaAlignment(same, same, false), spf::Error);
	Eigen::Matrix3Xd line = Eigen::Matrix3Xd::Zero(3, 3);
	line.row(0) << 0, 1, 2;	 // collinear: rank 1 < 2
	CHECK_THROWS_AS(umeyamaAlignment(line, line, false), spf::Error);
	CHECK_THROWS_AS(umeyamaAlignment(somePoints(), Eigen::Matrix3Xd::Zero(3, 4), false), spf::Error);
	CHECK_THROWS_AS(umeyamaAlignment(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0), false), spf::Error);
}
