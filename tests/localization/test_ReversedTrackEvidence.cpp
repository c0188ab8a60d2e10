// The reversed-track evidence against simulated Gauss-Markov GPS fixes (the importer's noise
// model): a set driving the odometry the wrong way since its first fixes is turned round within
// seconds of driving, through about where it started; a right track is never turned, whether
// the robot drives straight, turns round at a row end or stands.

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>

#include "libspf/localization/GpsBiasModel.h"
#include "libspf/localization/ReversedTrackEvidence.h"
#include "tests/support/GaussMarkovFixes.h"

namespace
{
constexpr double kDt = 1 / 3.4;

/** The robot: stands 10 s, drives 0.5 m/s along +y for 40 s, turns round on a 1.4 m radius,
 * drives back, and so on (a headland turn every 44 s). */
mrpt::math::TPoint2D truthAt(double t)
{
	const double drive = 40, turn = M_PI * 1.4 / 0.5;
	if (t < 10) return {0, 0};
	t -= 10;
	double x = 0, y = 0, dir = 1;
	while (true)
	{
		if (t < drive) return {x, y + dir * 0.5 * t};
		y += dir * 0.5 * drive, t -= drive;
		if (t < turn)
		{
			const double a = t / turn * M_PI;
			return {x + 1.4 * (1 - std::cos(a)), y + dir * 1.4 * std::sin(a)};
		}
		x += 2.8, t -= turn, dir = -dir;
	}
}

struct Outcome
{
	double time = -1;
	std::optional<spf::ReversedTrackEvidence::Reversal> reversal;
};

/** Feeds `seconds` of fixes; the estimated track is the truth, or (`reversed`) the truth
 * reflected through the point the robot starts from, shifted by `startError`. */
Outcome firstReversal(bool reversed, unsigned seed, double seconds, mrpt::math::TPoint2D startError = {0, 0})
{
	auto noise = spf::test::gaussMarkovNoiseWithoutOutliers(seed);
	spf::TGpsErrorOptions opt;
	spf::GpsBiasModel model(opt);
	spf::ReversedTrackEvidence evidence(true, opt.bias_tau_s);
	for (int k = 0; k * kDt < seconds; ++k)
	{
		const double t = k * kDt;
		const auto s = noise.sample(t);
		const auto truth = truthAt(t);
		const mrpt::math::TPoint2D fix(truth.x + s.east, truth.y + s.north);
		const mrpt::math::TPoint2D est = reversed ? mrpt::math::TPoint2D(-truth.x + startError.x, -truth.y + startError.y)
												  : truth;
		const double decay = model.predict(t);
		const double S = model.innovationVariance(s.statedSigma);
		evidence.scoreFix(t, est, fix, S, decay, model.biasVariance(), opt.outlier_sigmas);
		model.updateCovariance(S);
		if (auto r = evidence.decisiveReversal()) return {t, r};
	}
	return {};
}
}  // namespace

TEST_CASE("Reversed-track evidence: a track driven the wrong way is turned round, a right one never", "[localization]")
{
	int turned = 0, turnedWrong = 0;
	double latest = 0;
	for (unsigned seed = 1; seed <= 20; ++seed)
	{
		const mrpt::math::TPoint2D startError(0.6, -0.4);
		const auto wrong = firstReversal(true, seed, 200, startError);
		if (wrong.reversal)
		{
			++turned;
			latest = std::max(latest, wrong.time);
			// Turned through where the track stood when the window began, its start: the turned
			// track is the truth off by what the start was off.
			CHECK(wrong.reversal->centre.x == Approx(startError.x));
			CHECK(wrong.reversal->centre.y == Approx(startError.y));
			CHECK(wrong.reversal->since == Approx(0));
			CHECK(wrong.reversal->fixes.size() == std::size_t(std::floor(wrong.time / kDt + 1e-9)) + 1);
		}
		// 15 minutes of straight runs, turns and a start standing still.
		if (firstReversal(false, seed, 900).reversal) ++turnedWrong;
	}
	CHECK(turned == 20);
	CHECK(latest < 20);	 // the robot drives off after 10 s: seconds of driving, not a bias time
	CHECK(turnedWrong == 0);
}

TEST_CASE("Reversed-track evidence: turned, the track's past is mirrored and the evidence restarts", "[localization]")
{
	spf::ReversedTrackEvidence evidence(true, 30);
	// A track reflected through (5, 0) of a robot standing on noise-free fixes at (5, 0) and then
	// driving along +x: the estimate goes the other way.
	double S = 2, P = 1;
	std::optional<spf::ReversedTrackEvidence::Reversal> r;
	double t = 0;
	for (; t < 60 && !r; t += kDt)
	{
		const double x = t < 5 ? 5 : 5 + 0.5 * (t - 5);
		evidence.scoreFix(t, {10 - x, 0}, {x, 0}, S, 1.0, P, 4.0);
		r = evidence.decisiveReversal();
	}
	REQUIRE(r);
	CHECK(r->centre.x == Approx(5));
	CHECK(r->fixes.front().estimate.x == Approx(5));
	// The turned track's estimates are the fixes themselves here.
	for (const auto& f : r->fixes) CHECK(f.estimate.x == Approx(f.fix.x).margin(1e-9));
	CHECK(evidence.logOdds() == 0);
	CHECK_FALSE(evidence.decisiveReversal());
}

TEST_CASE("Reversed-track evidence: off, it never turns the set", "[localization]")
{
	spf::ReversedTrackEvidence evidence(false, 30);
	CHECK_FALSE(evidence.enabled());
	for (double t = 0; t < 60; t += kDt) evidence.scoreFix(t, {-t, 0}, {t, 0}, 2, 1.0, 1.0, 4.0);
	CHECK(evidence.logOdds() == 0);
	CHECK_FALSE(evidence.decisiveReversal());
}
