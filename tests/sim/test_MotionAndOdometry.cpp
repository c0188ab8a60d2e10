#include <catch2/catch.hpp>

#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>
#include <random>

#include "libspf/sim/OdometrySim.h"
#include "libspf/sim/Site.h"
#include "libspf/sim/Trajectory.h"

using namespace spf::sim;

namespace
{
Site smallSite(double bearing = 30, double curvature = 0.003)
{
	LayoutParams lp;
	lp.rows = 4;
	lp.rowLength = 10;
	lp.rowSpacing = 2.5;
	lp.vineSpacing = 1.0;
	lp.postEvery = 4;
	lp.rowBearingDeg = bearing;
	lp.curvature = curvature;
	return siteFromLayout(lp);
}

// A straight run along +x at constant speed.
std::vector<TruthSample> straightRun(int n, double step)
{
	std::vector<TruthSample> out(n);
	for (int i = 0; i < n; ++i) out[i].x = i * step, out[i].t = i * 0.1;
	return out;
}
}  // namespace

TEST_CASE("Site: layout rows, posts and names like the Riseholme survey", "[sim]")
{
	LayoutParams lp;  // defaults: Riseholme-like
	const Site site = siteFromLayout(lp);
	REQUIRE(site.rows.size() == 10);
	REQUIRE(site.landmarks.size() == 160);
	int posts = 0;
	for (const auto& lm : site.landmarks) posts += lm.cls == spf::LandmarkClass::Pole;
	CHECK(posts == 40);
	CHECK(site.landmarks.front().name == "row_1_post_0");
	CHECK(site.landmarks[1].name == "ROW01VINE01");
	// Centred: the local origin is the landmarks' centroid.
	double cx = 0, cy = 0;
	for (const auto& lm : site.landmarks) cx += lm.x, cy += lm.y;
	CHECK(std::abs(cx / 160) < 1e-9);
	CHECK(std::abs(cy / 160) < 1e-9);
	// Rows 2.5 m apart, along bearing 0 (north): consecutive landmarks of a row differ in y.
	CHECK(std::abs(site.landmarks[16].x - site.landmarks[0].x) == Approx(2.5));
	CHECK(site.landmarks[1].y - site.landmarks[0].y == Approx(16.9 / 15));
}

TEST_CASE("Trajectory: serpentine through every corridor, continuous, both directions", "[sim]")
{
	const Site site = smallSite();
	TrajectoryParams tp;
	const SerpentinePath fwd(site, tp);
	CHECK(fwd.corridorCount() == 3);
	tp.reverse = true;
	const SerpentinePath rev(site, tp);
	CHECK(rev.length() == Approx(fwd.length()));
	// The reverse path is the forward one driven backwards, heading flipped.
	for (double d = 0; d <= fwd.length(); d += 0.37)
	{
		double x1, y1, a1, x2, y2, a2;
		fwd.pose(d, x1, y1, a1);
		rev.pose(fwd.length() - d, x2, y2, a2);
		CHECK(std::hypot(x1 - x2, y1 - y2) < 1e-9);
		CHECK(std::abs(mrpt::math::wrapToPi(a1 - a2 + M_PI)) < 1e-9);
	}
	// Continuous position and heading (smooth arcs, no heading jumps).
	double px, py, pa;
	fwd.pose(0, px, py, pa);
	for (double d = 0.01; d <= fwd.length(); d += 0.01)
	{
		double x, y, a;
		fwd.pose(d, x, y, a);
		CHECK(std::hypot(x - px, y - py) < 0.0105);
		CHECK(std::abs(mrpt::math::wrapToPi(a - pa)) < 0.0105 / 1.25 + 1e-3);
		px = x, py = y, pa = a;
	}
	// Every corridor centre line is visited: row-frame lateral offsets of the path.
	std::vector<int> visits(3, 0);
	const std::vector<double> lanes{-2.5, 0.0, 2.5};
	for (double d = 0; d <= fwd.length(); d += 0.1)
	{
		double x, y, a, s, l;
		fwd.pose(d, x, y, a);
		site.frame.toRowFrame(x, y, s, l);
		for (int k = 0; k < 3; ++k)
			if (std::abs(l - lanes[k]) < 1e-6 && std::abs(s) < 4) ++visits[k];
	}
	for (int v : visits) CHECK(v > 50);
}

TEST_CASE("Trajectory: scripted stop, reverse and kidnap", "[sim]")
{
	const Site site = smallSite();
	TrajectoryParams tp;
	tp.speed = 1.0;
	tp.turnSpeed = 1.0;
	const SerpentinePath path(site, tp);
	std::vector<MotionEvent> ev(3);
	ev[0].type = MotionEvent::Type::Stop, ev[0].at = 2.0, ev[0].duration = 3.0;
	ev[1].type = MotionEvent::Type::Reverse, ev[1].at = 8.0, ev[1].distance = 1.5;
	ev[2].type = MotionEvent::Type::Kidnap, ev[2].at = 12.0, ev[2].to = 10.0;
	const auto s = simulateMotion(path, tp, ev, 10.0);
	auto at = [&](double t) { return s[static_cast<std::size_t>(std::lround(t * 10))]; };
	CHECK(at(2.0).pathPos == Approx(2.0));
	CHECK(at(2.1).pathPos == Approx(2.0));	// stopped
	CHECK(at(5.0).pathPos == Approx(2.0));
	CHECK(at(6.0).pathPos == Approx(3.0));	// driving again
	CHECK(at(8.0).pathPos == Approx(5.0));
	CHECK(at(9.0).pathPos == Approx(4.0));	// backing up
	CHECK(at(9.5).pathPos == Approx(3.5));
	CHECK(at(10.5).pathPos == Approx(4.5));	 // forward again
	CHECK_FALSE(at(12.0).teleported);
	CHECK(at(12.1).teleported);
	CHECK(at(12.1).pathPos == Approx(16.0));  // 12 m path + 10 m jump... from 6.0
	CHECK(s.back().pathPos == Approx(path.length()));
	// While reversing the heading still points forward along the path.
	CHECK(std::abs(mrpt::math::wrapToPi(at(9.0).yaw - at(8.0).yaw)) < 0.01);
}

TEST_CASE("OdometrySim: scale error, slip and heading drift as configured", "[sim]")
{
	const auto run = straightRun(2001, 0.05);  // 100 m in 5 cm steps
	SECTION("scale error alone scales the distance exactly")
	{
		OdometryParams p{};
		p.scaleError = 0.03;
		p.slipSigma = p.lateralSlipSigma = p.headingDriftDegPerM = p.headingNoiseDegPerSqrtM = 0;
		OdometrySim odo(p);
		std::mt19937_64 rng(1);
		mrpt::poses::CPose2D last;
		for (const auto& s : run) last = odo.step(s, rng);
		CHECK(last.x() == Approx(103.0).epsilon(1e-9));
		CHECK(std::abs(last.y()) < 1e-9);
		CHECK(std::abs(last.phi()) < 1e-12);
	}
	SECTION("heading drift alone turns the heading by drift x distance")
	{
		OdometryParams p{};
		p.scaleError = p.slipSigma = p.lateralSlipSigma = p.headingNoiseDegPerSqrtM = 0;
		p.headingDriftDegPerM = 0.2;
		OdometrySim odo(p);
		std::mt19937_64 rng(1);
		mrpt::poses::CPose2D last;
		for (const auto& s : run) last = odo.step(s, rng);
		CHECK(last.phi() == Approx(0.2 * 100 * M_PI / 180).epsilon(1e-6));
	}
	SECTION("slip: per-step relative distance error has the configured spread")
	{
		OdometryParams p{};
		p.scaleError = 0;
		p.slipSigma = 0.05;
		p.lateralSlipSigma = 0.02;
		p.headingDriftDegPerM = p.headingNoiseDegPerSqrtM = 0;
		OdometrySim odo(p);
		std::mt19937_64 rng(7);
		mrpt::poses::CPose2D prev = odo.step(run[0], rng);
		double s2 = 0, l2 = 0;
		for (std::size_t i = 1; i < run.size(); ++i)
		{
			const mrpt::poses::CPose2D cur = odo.step(run[i], rng);
			const mrpt::poses::CPose2D inc = cur - prev;
			s2 += std::pow(inc.x() / 0.05 - 1.0, 2);
			l2 += std::pow(inc.y() / 0.05, 2);
			prev = cur;
		}
		CHECK(std::sqrt(s2 / 2000) == Approx(0.05).epsilon(0.08));
		CHECK(std::sqrt(l2 / 2000) == Approx(0.02).epsilon(0.08));
	}
	SECTION("heading noise grows as sqrt(distance)")
	{
		OdometryParams p{};
		p.scaleError = p.slipSigma = p.lateralSlipSigma = p.headingDriftDegPerM = 0;
		p.headingNoiseDegPerSqrtM = 0.5;
		double sum2 = 0;
		const int trials = 400;
		const auto shortRun = straightRun(201, 0.05);  // 10 m
		for (int k = 0; k < trials; ++k)
		{
			OdometrySim odo(p);
			std::mt19937_64 rng(1000 + k);
			mrpt::poses::CPose2D last;
			for (const auto& s : shortRun) last = odo.step(s, rng);
			sum2 += last.phi() * last.phi();
		}
		const double expected = 0.5 * std::sqrt(10.0) * M_PI / 180;
		CHECK(std::sqrt(sum2 / trials) == Approx(expected).epsilon(0.1));
	}
	SECTION("heading scale error scales the measured turns")
	{
		OdometryParams p{};
		p.scaleError = p.slipSigma = p.lateralSlipSigma = p.headingDriftDegPerM = p.headingNoiseDegPerSqrtM = 0;
		p.headingScaleError = 0.05;
		OdometrySim odo(p);
		std::mt19937_64 rng(1);
		// A quarter circle of radius 2 m in 1 deg steps: the true turn is 90 deg.
		mrpt::poses::CPose2D last;
		for (int k = 0; k <= 90; ++k)
		{
			TruthSample s;
			const double a = k * M_PI / 180;
			s.x = 2 * std::sin(a);
			s.y = 2 * (1 - std::cos(a));
			s.yaw = a;
			last = odo.step(s, rng);
		}
		CHECK(last.phi() == Approx(1.05 * M_PI / 2).epsilon(1e-9));
	}
	SECTION("a kidnap moves the robot, not the odometry")
	{
		OdometryParams p{};
		OdometrySim odo(p);
		std::mt19937_64 rng(1);
		TruthSample a, b;
		b.x = 50;
		b.teleported = true;
		odo.step(a, rng);
		const auto after = odo.step(b, rng);
		CHECK(after.x() == 0);
		CHECK(after.y() == 0);
	}
}

TEST_CASE("OdometrySim: turn noise grows as sqrt(angle turned), on top of the over-rotation", "[sim]")
{
	// A U-turn on the spot: 180 degrees in 90 steps, no translation.
	std::vector<TruthSample> turn(91);
	for (int i = 0; i < 91; ++i) turn[i].yaw = mrpt::math::wrapToPi(i * M_PI / 90), turn[i].t = i * 0.1;
	OdometryParams p{};
	p.scaleError = p.slipSigma = p.lateralSlipSigma = p.headingDriftDegPerM = p.headingNoiseDegPerSqrtM = 0;
	p.headingScaleError = 0.18;
	p.turnNoiseDegPerSqrtRad = 3.0;
	double sum = 0, sum2 = 0;
	const int trials = 400;
	for (int k = 0; k < trials; ++k)
	{
		OdometrySim odo(p);
		std::mt19937_64 rng(500 + k);
		double total = 0;
		mrpt::poses::CPose2D prev = odo.step(turn[0], rng);
		for (std::size_t i = 1; i < turn.size(); ++i)
		{
			const mrpt::poses::CPose2D cur = odo.step(turn[i], rng);
			total += mrpt::math::wrapToPi(cur.phi() - prev.phi());
			prev = cur;
		}
		const double err = total - 1.18 * M_PI;	 // over-rotated by 18 %
		sum += err;
		sum2 += err * err;
	}
	const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
	CHECK(std::abs(mean) < 0.01);  // the noise is zero-mean: the ratio stays 1.18
	CHECK(sd == Approx(3.0 * std::sqrt(M_PI) * M_PI / 180).epsilon(0.1));
}

TEST_CASE("Trajectory: a recorded route is driven as recorded, forwards and backwards, and cut into excerpts", "[sim]")
{
	// An L-shaped route at 0.5 m/s with 1 cm jitter, recorded at 2 Hz; a pause at the corner.
	std::vector<spf::TumPose> route;
	std::mt19937_64 rng(3);
	std::normal_distribution<double> jitter(0.0, 0.01);
	double t = 100;
	for (int i = 0; i <= 40; ++i, t += 0.5) route.push_back(spf::TumPose::planar(t, 0.25 * i + jitter(rng), jitter(rng), 0));
	for (int i = 0; i < 6; ++i, t += 0.5) route.push_back(spf::TumPose::planar(t, 10 + jitter(rng), jitter(rng), 0));
	for (int i = 1; i <= 40; ++i, t += 0.5) route.push_back(spf::TumPose::planar(t, 10 + jitter(rng), 0.25 * i + jitter(rng), 0));
	TrajectoryParams tp;
	tp.route = "test route";
	const auto fwd = routeMotion(route, tp, 4.0);  // twice the recording's rate
	CHECK(fwd.front().t == 0);
	CHECK(fwd.back().t == Approx(route.back().t - route.front().t).margin(0.25));
	// Positions follow the route within the smoothing (+-0.5 m of path: no more than the
	// jitter on the straights, the corner is cut by a few centimetres).
	for (const auto& s : fwd)
	{
		const double toRoute = std::min(std::abs(s.y), std::abs(s.x - 10));
		CHECK(toRoute < 0.12);
	}
	const auto headingAt = [](const std::vector<TruthSample>& v, double x, double y) {
		const TruthSample* best = &v.front();
		for (const auto& s : v)
			if (std::hypot(s.x - x, s.y - y) < std::hypot(best->x - x, best->y - y)) best = &s;
		return best->yaw;
	};
	CHECK(headingAt(fwd, 5, 0) == Approx(0).margin(0.03));  // along +x, jitter smoothed out
	CHECK(headingAt(fwd, 10, 5) == Approx(M_PI / 2).margin(0.03));
	// The pause: positions held, heading held.
	int still = 0;
	for (std::size_t i = 1; i < fwd.size(); ++i) still += std::hypot(fwd[i].x - fwd[i - 1].x, fwd[i].y - fwd[i - 1].y) < 0.01;
	CHECK(still >= 8);

	tp.reverse = true;
	const auto rev = routeMotion(route, tp, 4.0);
	REQUIRE(rev.size() == fwd.size());
	CHECK(rev.front().x == Approx(fwd.back().x).margin(1e-9));
	CHECK(rev.back().y == Approx(fwd.front().y).margin(1e-9));
	CHECK(std::abs(mrpt::math::wrapToPi(headingAt(rev, 10, 5) + M_PI / 2)) < 0.03);	 // driving -y now

	tp.reverse = false;
	tp.startAt = 5;
	tp.maxDuration = 10;
	const auto cut = routeMotion(route, tp, 4.0);
	CHECK(cut.front().t == 0);
	CHECK(cut.front().pathPos >= 5);
	CHECK(cut.front().x == Approx(5).margin(0.15));
	CHECK(cut.back().t == Approx(10).margin(0.01));

	tp.startAt = 1000;
	CHECK_THROWS_WITH(routeMotion(route, tp, 4.0), Catch::Contains("start_at"));
	tp.startAt = 0;
	std::vector<spf::TumPose> bad{route[1], route[0]};
	CHECK_THROWS_WITH(routeMotion(bad, tp, 4.0), Catch::Contains("timestamps must increase"));
}
