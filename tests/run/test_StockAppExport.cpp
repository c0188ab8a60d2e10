// The odometry actions exported for the stock pf-localization app carry the noise of our own
// motion model (OdometryMotionModel), including its heading random walk per sqrt(metre) and
// the uncertainty of the rotation-scale estimate, and keep it through MRPT's serialization
// (which rebuilds each action's Gaussian from its model options when the rawlog is read).

#include <catch2/catch.hpp>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>

#include "libspf/localization/OdometryMotionModel.h"
#include "libspf/run/StockAppConfig.h"

namespace
{
mrpt::math::CMatrixDouble33 covarianceOf(const mrpt::obs::CActionRobotMovement2D& move)
{
	const auto g = std::dynamic_pointer_cast<mrpt::poses::CPosePDFGaussian>(move.poseChange.get_ptr());
	REQUIRE(g);
	return g->cov;
}

mrpt::obs::CActionRobotMovement2D exported(const spf::TOdometryMotionOptions& m, const mrpt::poses::CPose2D& inc,
	double scale, double scaleStd)
{
	mrpt::obs::CActionRobotMovement2D move;
	move.computeFromOdometry(inc, spf::stockMotionModel(m, inc, scale, scaleStd));
	return move;
}
}  // namespace

TEST_CASE("an exported action's Gaussian has our model's std. devs. for its increment", "[run]")
{
	spf::TOdometryMotionOptions m;	// defaults: 0.05 / 0.03 per m, 2 deg/sqrt(m), 0.05 per rad
	const double scale = 0.8, scaleStd = 0.05;
	// Turning: the heading's std. dev. is ours with the scale's uncertainty added.
	const double turned = mrpt::DEG2RAD(20.0);
	const auto turning = covarianceOf(exported(m, mrpt::poses::CPose2D(0.4, 0.0, turned), scale, scaleStd));
	const double rotation = std::hypot(0.05 * scale * turned, mrpt::DEG2RAD(2.0) * std::sqrt(0.4));
	CHECK(std::sqrt(turning(2, 2)) == Approx(std::hypot(rotation, scaleStd * turned)).epsilon(1e-9));

	// Straight: along the increment our along-track std. dev. (the larger of along and
	// sideways); across it MRPT adds the heading noise times the distance.
	const auto straight = covarianceOf(exported(m, mrpt::poses::CPose2D(0.4, 0.0, 0.0), scale, scaleStd));
	const double along = 0.05 * 0.4, heading = mrpt::DEG2RAD(2.0) * std::sqrt(0.4);
	CHECK(std::sqrt(straight(0, 0)) == Approx(along).epsilon(1e-9));
	CHECK(std::sqrt(straight(2, 2)) == Approx(heading).epsilon(1e-9));
	CHECK(straight(1, 1) == Approx(along * along + 0.4 * 0.4 * heading * heading).epsilon(1e-9));

	// A standing robot keeps the minimums (its set must stay alive).
	const auto still = covarianceOf(exported(m, mrpt::poses::CPose2D(0, 0, 0), 1.0, 0.0));
	CHECK(std::sqrt(still(0, 0)) == Approx(m.translation_sigma_min));
	CHECK(std::sqrt(still(2, 2)) == Approx(mrpt::DEG2RAD(m.rotation_sigma_min_deg)));
}

TEST_CASE("an exported action keeps its noise through MRPT's serialization", "[run]")
{
	const spf::TOdometryMotionOptions m;
	const auto move = exported(m, mrpt::poses::CPose2D(0.1, 0.01, 0.05), 1.1, 0.02);
	mrpt::io::CMemoryStream buffer;
	auto out = mrpt::serialization::archiveFrom(buffer);
	out << move;
	buffer.Seek(0);
	auto in = mrpt::serialization::archiveFrom(buffer);
	mrpt::obs::CActionRobotMovement2D read;
	in >> read;
	const auto a = covarianceOf(move), b = covarianceOf(read);
	for (int i = 0; i < 3; ++i)
		CHECK(b(i, i) == Approx(a(i, i)).epsilon(1e-6));
}

// The heading random walk is per sqrt(metre): over a 10 m straight drive in 0.1 m steps our
// model spreads the heading by 2 deg * sqrt(10) = 6.3 deg. MRPT's per-metre coefficient a3,
// which the export used before, gave 0.035 rad/m * 0.1 m * sqrt(100) = 2.0 deg: a stock
// filter three times too sure of its heading.
TEST_CASE("over a straight drive the exported actions spread the heading as our model does", "[run]")
{
	const spf::TOdometryMotionOptions m;
	const mrpt::poses::CPose2D inc(0.1, 0, 0);
	const int steps = 100, particles = 4000;
	mrpt::random::CRandomGenerator rng(7);
	const spf::OdometryMotionModel model(m);
	double sum2 = 0;
	for (int k = 0; k < particles; ++k)
	{
		spf::VineyardParticle p;
		for (int s = 0; s < steps; ++s) model.propagate(p, inc, rng);
		sum2 += p.phi * p.phi;
	}
	const double ours = std::sqrt(sum2 / particles);
	// The exported Gaussians are independent per step: their heading variances add up.
	const double exportedStd = std::sqrt(steps * covarianceOf(exported(m, inc, 1.0, 0.0))(2, 2));
	CHECK(ours == Approx(mrpt::DEG2RAD(2.0) * std::sqrt(10.0)).epsilon(0.05));
	CHECK(exportedStd == Approx(ours).epsilon(0.05));
}
