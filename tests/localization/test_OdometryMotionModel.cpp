// The odometry motion model: the rotation scale corrects every heading change, the noise has
// the configured spread, and the calibration prior is drawn as configured.

#include <catch2/catch.hpp>

#include <cmath>

#include "libspf/localization/OdometryMotionModel.h"

using spf::OdometryMotionModel;
using spf::TOdometryMotionOptions;
using spf::VineyardParticle;

namespace
{
TOdometryMotionOptions noiseless()
{
	TOdometryMotionOptions o;
	o.translation_sigma_per_m = o.lateral_sigma_per_m = o.rotation_sigma_per_rad = o.rotation_sigma_per_sqrt_m_deg = 0;
	o.translation_sigma_min = 1e-9;
	o.rotation_sigma_min_deg = 1e-9;
	o.rotation_scale_walk = 0;
	return o;
}
}  // namespace

TEST_CASE("Motion model: a U-turn reported 1.2x too large ends at 180 deg with scale 1/1.2", "[localization]")
{
	const OdometryMotionModel model(noiseless());
	mrpt::random::CRandomGenerator rng(1);
	// An odometry that over-rotates by 1.2: 80 arcs of 0.05 m, each reported turning
	// 1.2 * pi / 80 rad, its chord at half that turn (as odometry integrates it).
	VineyardParticle calibrated, raw;
	calibrated.rotationScale = 1 / 1.2;
	raw.rotationScale = 1.0;
	for (int k = 0; k < 80; ++k)
	{
		const double turn = 1.2 * M_PI / 80;
		const mrpt::poses::CPose2D inc(0.05 * std::cos(turn / 2), 0.05 * std::sin(turn / 2), turn);
		model.propagate(calibrated, inc, rng);
		model.propagate(raw, inc, rng);
	}
	CHECK(std::abs(std::abs(calibrated.phi) - M_PI) < 1e-6);
	CHECK(std::abs(raw.phi - (1.2 * M_PI - 2 * M_PI)) < 1e-6);
	// A half circle of length 4 m: diameter 4 / (pi / 2) ... the calibrated track ends on the
	// circle's far side, x back near the start, y = 2 r.
	const double r = 4.0 / M_PI;
	CHECK(calibrated.x == Approx(0).margin(0.01));
	CHECK(calibrated.y == Approx(2 * r).margin(0.01));
}

TEST_CASE("Motion model: reversing moves backwards", "[localization]")
{
	const OdometryMotionModel model(noiseless());
	mrpt::random::CRandomGenerator rng(1);
	VineyardParticle p;
	p.phi = M_PI / 2;
	model.propagate(p, mrpt::poses::CPose2D(-1.0, 0, 0), rng);
	CHECK(p.x == Approx(0).margin(1e-6));
	CHECK(p.y == Approx(-1.0));
}

TEST_CASE("Motion model: noise spread as configured", "[localization]")
{
	TOdometryMotionOptions o = noiseless();
	o.translation_sigma_per_m = 0.05;
	o.lateral_sigma_per_m = 0.02;
	o.rotation_sigma_per_sqrt_m_deg = 2.0;
	o.rotation_sigma_per_rad = 0.1;
	const OdometryMotionModel model(o);
	mrpt::random::CRandomGenerator rng(7);
	const int n = 20000;
	double sx = 0, sxx = 0, sy = 0, syy = 0, sp = 0, spp = 0, st = 0, stt = 0;
	for (int i = 0; i < n; ++i)
	{
		VineyardParticle p;	 // heading 0: along x
		model.propagate(p, mrpt::poses::CPose2D(1.0, 0, 0), rng);
		sx += p.x, sxx += p.x * p.x, sy += p.y, syy += p.y * p.y, sp += p.phi, spp += p.phi * p.phi;
		VineyardParticle q;
		model.propagate(q, mrpt::poses::CPose2D(0, 0, 1.0), rng);  // turning on the spot
		st += q.phi, stt += q.phi * q.phi;
	}
	auto sd = [n](double s, double ss) { return std::sqrt(ss / n - (s / n) * (s / n)); };
	CHECK(sx / n == Approx(1.0).margin(0.002));
	CHECK(sd(sx, sxx) == Approx(0.05).epsilon(0.03));
	// The side slip, plus the heading noise applied at mid-increment (half of it, over 1 m).
	CHECK(sd(sy, syy) == Approx(std::hypot(0.02, 0.5 * mrpt::DEG2RAD(2.0))).epsilon(0.03));
	CHECK(sd(sp, spp) == Approx(mrpt::DEG2RAD(2.0)).epsilon(0.03));
	CHECK(st / n == Approx(1.0).margin(0.003));
	CHECK(sd(st, stt) == Approx(0.1).epsilon(0.03));
}

TEST_CASE("Motion model: the rotation scale prior and its bounds", "[localization]")
{
	TOdometryMotionOptions o;
	o.rotation_scale_prior = 0.9;
	o.rotation_scale_prior_sigma = 0.1;
	const OdometryMotionModel model(o);
	mrpt::random::CRandomGenerator rng(3);
	double s = 0, ss = 0;
	const int n = 20000;
	for (int i = 0; i < n; ++i)
	{
		VineyardParticle p;
		model.drawRotationScale(p, rng);
		CHECK(p.rotationScale >= o.rotation_scale_min);
		CHECK(p.rotationScale <= o.rotation_scale_max);
		s += p.rotationScale, ss += p.rotationScale * p.rotationScale;
	}
	CHECK(s / n == Approx(0.9).margin(0.003));
	CHECK(std::sqrt(ss / n - (s / n) * (s / n)) == Approx(0.1).epsilon(0.03));
	// Out of range options are refused.
	o.rotation_scale_prior = 2.0;
	CHECK_THROWS(o.validate());
}

TEST_CASE("Motion model: the translation scale multiplies the distance and walks only with it", "[localization]")
{
	TOdometryMotionOptions o;
	o.translation_sigma_per_m = 0;
	o.lateral_sigma_per_m = 0;
	o.translation_sigma_min = 1e-9;
	o.rotation_sigma_min_deg = 1e-6;
	o.rotation_sigma_per_sqrt_m_deg = 0;
	const OdometryMotionModel model(o);
	mrpt::random::CRandomGenerator rng(4);
	// A particle that knows the odometry over-reports by 5 % moves 0.95 m per reported metre.
	VineyardParticle p;
	p.translationScale = 1 / 1.05;
	for (int i = 0; i < 10; ++i) model.propagate(p, mrpt::poses::CPose2D(0.1, 0, 0), rng);
	CHECK(p.x == Approx(1 / 1.05).margin(0.003));  // the scale walks a little on the way
	CHECK(p.translationScale != 1 / 1.05);	// it walked: 0.002 per sqrt(m)
	CHECK(std::abs(p.translationScale - 1 / 1.05) < 0.02);
	// Standing still, it does not walk.
	const double before = p.translationScale;
	for (int i = 0; i < 10; ++i) model.propagate(p, mrpt::poses::CPose2D(0, 0, 0), rng);
	CHECK(p.translationScale == before);
	// Its prior: N(1, sigma), and none without one.
	double s = 0, ss = 0;
	const int n = 20000;
	for (int i = 0; i < n; ++i)
	{
		VineyardParticle q;
		model.drawTranslationScale(q, rng);
		s += q.translationScale, ss += q.translationScale * q.translationScale;
	}
	CHECK(s / n == Approx(1.0).margin(0.002));
	CHECK(std::sqrt(ss / n - (s / n) * (s / n)) == Approx(o.translation_scale_prior_sigma).epsilon(0.03));
	o.translation_scale_prior_sigma = 0;
	VineyardParticle q;
	q.translationScale = 0.9;
	OdometryMotionModel(o).drawTranslationScale(q, rng);
	CHECK(q.translationScale == 1.0);
	o.translation_scale_walk = -1;
	CHECK_THROWS(o.validate());
}
