// The hypothesis mechanism against simulated Gauss-Markov GPS fixes (the importer's noise
// model): the across-row evidence moves a track that is one row off back, within the time the
// bias needs to decorrelate, and never moves a right track; the copies move along the rows only.

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "libspf/localization/AliasingHypotheses.h"
#include "libspf/localization/GpsBiasModel.h"
#include "tests/support/GaussMarkovFixes.h"

namespace
{
const spf::AliasingShifts kShifts{mrpt::math::TPoint2D(2.7, 0), mrpt::math::TPoint2D(0, 1.1)};

/** Feeds `evidence` `seconds` of 3.4 Hz fixes of a robot driving along y at 0.5 m/s (Gauss-Markov
 * noise of `seed`); the estimated track is the true one plus offsetAt(t) across the rows. After
 * each fix calls afterFix(t, truth, track, fix); stops early when it returns true. */
template <class Offset, class AfterFix>
void driveAlongTheRows(spf::AcrossRowEvidence& evidence, unsigned seed, double seconds, Offset offsetAt, AfterFix afterFix,
	double outlierSigmas = spf::TGpsErrorOptions{}.outlier_sigmas)
{
	auto noise = spf::test::gaussMarkovNoiseWithoutOutliers(seed);
	spf::TGpsErrorOptions opt;
	spf::GpsBiasModel model(opt);
	const double dt = 1 / 3.4;
	for (int k = 0; k * dt < seconds; ++k)
	{
		const double t = k * dt;
		const auto s = noise.sample(t);
		const mrpt::math::TPoint2D truth(0, 0.5 * t), fix(truth.x + s.east, truth.y + s.north);
		const double decay = model.predict(t);
		const double S = model.innovationVariance(s.statedSigma);
		const mrpt::math::TPoint2D track(truth.x + offsetAt(t), truth.y);
		evidence.scoreFix(t, track, fix, S, decay, model.biasVariance(), outlierSigmas);
		model.updateCovariance(S);
		if (afterFix(t, truth, track, fix)) return;
	}
}

/** The track is `offset` off from `offsetFrom` [s] on. Returns the time of the first move (or -1)
 * and the move. */
std::pair<double, std::optional<spf::AcrossRowEvidence::Move>> firstMove(
	double offset, unsigned seed, double seconds, double offsetFrom = 0)
{
	spf::AcrossRowEvidence evidence(spf::THypothesisOptions{}, kShifts);
	std::pair<double, std::optional<spf::AcrossRowEvidence::Move>> first{-1, std::nullopt};
	driveAlongTheRows(
		evidence, seed, seconds, [&](double t) { return t >= offsetFrom ? offset : 0.0; },
		[&](double t, const mrpt::math::TPoint2D&, const mrpt::math::TPoint2D&, const mrpt::math::TPoint2D&) {
			if (const auto move = evidence.decisiveMove()) first = {t, move};
			return first.second.has_value();
		});
	return first;
}

/** The track `offset` off, no move taken: the RMS distance from the truth of the track moved by
 * its expected shift (shiftPosterior), over [from, to) s, and the mean standard deviation of the
 * shift across the rows there. */
std::pair<double, double> errorOverCorridors(double offset, unsigned seed, double from, double to)
{
	spf::AcrossRowEvidence evidence(spf::THypothesisOptions{}, kShifts);
	double sum2 = 0, sumSigma = 0;
	int n = 0;
	driveAlongTheRows(
		evidence, seed, to, [&](double) { return offset; },
		[&](double t, const mrpt::math::TPoint2D& truth, const mrpt::math::TPoint2D& track, const mrpt::math::TPoint2D&) {
			if (t < from) return false;
			const auto post = evidence.shiftPosterior();
			CHECK(post.varYY == 0);	 // the rows run along y: the shift is across them only
			sum2 += std::pow(track.x + post.mean.x - truth.x, 2);
			sumSigma += std::sqrt(post.varXX);
			++n;
			return false;
		});
	return {std::sqrt(sum2 / n), sumSigma / n};
}
}  // namespace

TEST_CASE("Across-row evidence: the expected shift brings a track one row off towards the truth", "[localization]")
{
	// No move taken: from the first seconds on, the track moved by its expected shift is near
	// the truth whether the track is one row off or right.
	double off2 = 0, right2 = 0, offSigma = 0, rightSigma = 0;
	const int seeds = 20;
	for (unsigned seed = 1; seed <= seeds; ++seed)
	{
		const auto [offRms, offS] = errorOverCorridors(2.7, seed, 5, 60);
		const auto [rightRms, rightS] = errorOverCorridors(0, seed, 5, 60);
		off2 += offRms * offRms, right2 += rightRms * rightRms;
		offSigma += offS, rightSigma += rightS;
	}
	const double offRms = std::sqrt(off2 / seeds), rightRms = std::sqrt(right2 / seeds);
	INFO("RMS over corridors, 5-60 s: one row off " << offRms << " m, right " << rightRms << " m");
	INFO("mean shift sigma: one row off " << offSigma / seeds << " m, right " << rightSigma / seeds << " m");
	CHECK(offRms < 0.6);  // against 2.7 m where the track stands; measured 0.25 m
	CHECK(rightRms < 0.8);	// the price of weighing both neighbours; measured 0.46 m
	// Before the first fix, and when off, no shift is expected.
	const auto none = spf::AcrossRowEvidence(spf::THypothesisOptions{}, kShifts).shiftPosterior();
	CHECK(none.mean.x == 0);
	CHECK(none.varXX == Approx(2.0 / 3 * 2.7 * 2.7));  // three equal odds: k in {-1, 0, 1}
	spf::THypothesisOptions offOptions;
	offOptions.across_rows = false;
	const auto off = spf::AcrossRowEvidence(offOptions, kShifts).shiftPosterior();
	CHECK((off.mean.x == 0 && off.varXX == 0));
}

TEST_CASE("Across-row evidence: the fixes weigh with the model's Gaussian, and a fix beyond outlier_sigmas says nothing", "[localization]")
{
	// Reference: the batch log-likelihood of all the fixes under each track, the white noise
	// and the Gauss-Markov bias as one Gaussian per axis (covariance sigma_b^2 exp(-|ti - tj| /
	// tau) + white^2 I), against the evidence's one Kalman filter per track. With no fix beyond
	// outlier_sigmas the two log Bayes factors are the same (the prediction error
	// decomposition); a heavy-tailed weight (a Student-t) would not be.
	for (unsigned seed = 1; seed <= 5; ++seed)
	{
		const spf::TGpsErrorOptions opt;
		spf::AcrossRowEvidence evidence(spf::THypothesisOptions{}, kShifts);
		const double noOutliers = 1e3;
		std::vector<double> times;
		std::vector<mrpt::math::TPoint2D> residuals;  // fix minus track
		driveAlongTheRows(
			evidence, seed, 20, [](double) { return 2.7; },
			[&](double t, const mrpt::math::TPoint2D&, const mrpt::math::TPoint2D& track, const mrpt::math::TPoint2D& fix) {
				times.push_back(t);
				residuals.emplace_back(fix.x - track.x, fix.y - track.y);
				return false;
			},
			noOutliers);
		// The white part of the innovation variance: what the model adds to its bias variance.
		spf::GpsBiasModel model(opt);
		model.predict(0);
		const double white2 =
			model.innovationVariance(spf::test::gaussMarkovNoiseWithoutOutliers(seed).sample(0).statedSigma) -
			model.biasVariance();
		const auto n = Eigen::Index(times.size());
		Eigen::MatrixXd cov(n, n);
		for (Eigen::Index i = 0; i < n; ++i)
			for (Eigen::Index j = 0; j < n; ++j)
				cov(i, j) = opt.bias_sigma * opt.bias_sigma * std::exp(-std::abs(times[i] - times[j]) / opt.bias_tau_s) +
					(i == j ? white2 : 0.0);
		const Eigen::LLT<Eigen::MatrixXd> chol(cov);
		REQUIRE(chol.info() == Eigen::Success);
		auto logLikelihood = [&](double shiftX) {	 // up to the constant all tracks share
			Eigen::VectorXd rx(n), ry(n);
			for (Eigen::Index i = 0; i < n; ++i) rx(i) = residuals[i].x - shiftX, ry(i) = residuals[i].y;
			return -0.5 * (rx.dot(chol.solve(rx)) + ry.dot(chol.solve(ry)));
		};
		const auto [back, on] = evidence.logOdds();
		INFO("seed " << seed);
		CHECK(back == Approx(logLikelihood(-kShifts.acrossRows->x) - logLikelihood(0)).epsilon(1e-6));
		CHECK(on == Approx(logLikelihood(kShifts.acrossRows->x) - logLikelihood(0)).epsilon(1e-6));
		CHECK(back > 0);  // the truth is one row back: the fixes say so after 20 s

		// A fix 100 m off is beyond outlier_sigmas for every track: the odds do not move.
		spf::AcrossRowEvidence robust(spf::THypothesisOptions{}, kShifts);
		spf::GpsBiasModel m(opt);
		m.predict(0);
		const double S = m.innovationVariance(1.414);
		robust.scoreFix(0, {0, 0}, {0.3, 0.2}, S, 1, m.biasVariance(), opt.outlier_sigmas);
		const auto before = robust.logOdds();
		robust.scoreFix(1, {0, 0.5}, {100, 0.5}, S, std::exp(-1 / opt.bias_tau_s), m.biasVariance(), opt.outlier_sigmas);
		CHECK(robust.logOdds().first == Approx(before.first).margin(1e-12));
		CHECK(robust.logOdds().second == Approx(before.second).margin(1e-12));
	}
}

TEST_CASE("Across-row evidence: the scans weigh the expected shift, not the moves, and fade", "[localization]")
{
	// No fix yet: the three offsets are equally likely. Scans that rule out the shift back (the
	// edge of the vineyard) leave the track and the shift on, at half a row on average.
	spf::AcrossRowEvidence evidence(spf::THypothesisOptions{}, kShifts);
	evidence.scoreScan({-10, -60, -10}, 0.5, 1.0);
	auto post = evidence.shiftPosterior();
	CHECK(post.mean.x == Approx(0.5 * 2.7).margin(1e-6));
	CHECK(post.varXX == Approx(0.25 * 2.7 * 2.7).margin(1e-6));
	CHECK_FALSE(evidence.decisiveMove());  // 25 nats, but not from the fixes
	// Faded by a bias correlation time per scan, the old scans' word wears off.
	for (int k = 0; k < 10; ++k) evidence.scoreScan({0, 0, 0}, 0.5, std::exp(-1.0));
	post = evidence.shiftPosterior();
	CHECK(std::abs(post.mean.x) < 0.01);
}

TEST_CASE("Across-row evidence: a track one row off is moved back, a right one is not", "[localization]")
{
	int movedBack = 0, movedWrong = 0;
	double latest = 0;
	for (unsigned seed = 1; seed <= 20; ++seed)
	{
		const auto [t, move] = firstMove(2.7, seed, 300);
		if (move && move->shift.x == Approx(-2.7) && move->shift.y == Approx(0))
		{
			++movedBack;
			latest = std::max(latest, t);
			// The set's bias mean had absorbed part of the offset (never more): it gives it back.
			// A move on the first fix (seed 3: its Gaussian weight makes one fix decisive) carries
			// one-fix bias estimates, which have absorbed nothing yet.
			INFO("seed " << seed << " moved at " << t << " s");
			if (t > 0)
			{
				CHECK(move->bias.x >= -0.5);
				CHECK(move->bias.x <= 2.7 + 0.5);
			}
		}
		const auto [t0, wrong] = firstMove(0.0, seed, 300);
		if (wrong) ++movedWrong;
	}
	CHECK(movedBack == 20);
	CHECK(latest < 90);  // a few bias correlation times (30 s); 50 s measured
	CHECK(movedWrong == 0);
}

TEST_CASE("Across-row evidence: a move says since when the track was off", "[localization]")
{
	// Right for the first 120 s, then one row off: the shift's log Bayes factor falls, then
	// rises; where it was lowest is the changepoint the smoother shifts the past from. The
	// bias wanders (sigma 1 m, tau 30 s), so the lowest point is often reached a little early.
	std::vector<double> errors, fromStartSince;
	for (unsigned seed = 1; seed <= 20; ++seed)
	{
		if (const auto [t, move] = firstMove(2.7, seed, 400, 120); move)
		{
			errors.push_back(move->since - 120);
			CHECK(move->since <= t);
		}
		if (const auto [t0, fromStart] = firstMove(2.7, seed, 400); fromStart) fromStartSince.push_back(fromStart->since);
	}
	std::sort(errors.begin(), errors.end());
	std::sort(fromStartSince.begin(), fromStartSince.end());
	INFO("changepoint minus 120 s: " << Catch::Detail::stringify(errors));
	INFO("off from the start, changepoint: " << Catch::Detail::stringify(fromStartSince));
	REQUIRE(errors.size() >= 10);  // measured: 12 of 20 moved within 400 s
	REQUIRE(fromStartSince.size() >= 15);
	CHECK(std::abs(errors[errors.size() / 2]) < 20);  // measured: median -12 s
	CHECK(fromStartSince[fromStartSince.size() / 2] < 5);  // the first fix (or before)
}

TEST_CASE("Across-row evidence: off when the options say so or the map has no rows", "[localization]")
{
	spf::THypothesisOptions off;
	off.across_rows = false;
	CHECK_FALSE(spf::AcrossRowEvidence(off, kShifts).enabled());
	CHECK_FALSE(spf::AcrossRowEvidence(spf::THypothesisOptions{}, spf::AliasingShifts{}).enabled());
	CHECK(spf::AcrossRowEvidence(spf::THypothesisOptions{}, kShifts).enabled());
}

TEST_CASE("Aliasing copies: the least likely share is replaced by copies one vine along the rows", "[localization]")
{
	spf::THypothesisOptions opt;
	opt.fraction = 0.1;
	spf::AliasingHypotheses hyp(opt, kShifts);
	std::vector<spf::VineyardParticle> parts(100);
	std::vector<double> logW(100, 0.0);
	for (std::size_t i = 0; i < parts.size(); ++i) logW[i] = i < 10 ? -50.0 : 0.0;	 // the 10 to replace
	mrpt::random::CRandomGenerator rng(7);
	REQUIRE(hyp.inject(parts, logW, 1.0, rng) == 10);
	for (std::size_t i = 0; i < parts.size(); ++i)
	{
		if (i >= 10)
		{
			CHECK(parts[i].x == 0);
			CHECK(parts[i].y == 0);
			continue;
		}
		CHECK(parts[i].x == 0);	 // never across the rows
		CHECK(std::abs(parts[i].y) == Approx(1.1));
		CHECK(parts[i].biasY == Approx(-parts[i].y));
		CHECK(logW[i] == Approx(-0.5 * 1.1 * 1.1 / 1.0));	// priced by the bias prior
	}
}

TEST_CASE("Aliasing copies: a copy pays what its source's recent scans say of its claimed past", "[localization]")
{
	spf::THypothesisOptions opt;
	opt.fraction = 0.5;
	spf::AliasingHypotheses hyp(opt, kShifts);
	REQUIRE(hyp.makesCopies());
	// Scored at whole vine spacings along the rows, the track itself in the middle.
	const auto& moves = hyp.scoredTranslations();
	for (int k = 0; k < spf::AliasingHypotheses::kScoredModes; ++k)
	{
		CHECK(moves[std::size_t(k)].x == 0);
		CHECK(moves[std::size_t(k)].y == Approx(1.1 * (k - 2)).margin(1e-12));
	}
	// Every source saw scans that fit 4 nats worse one vine on, 1 nat better one vine back.
	std::vector<spf::VineyardParticle> parts(100);
	for (auto& p : parts) p.alongEvidenceOn = -4.0, p.alongEvidenceBack = 1.0;
	std::vector<double> logW(100, 0.0);
	for (std::size_t i = 0; i < 50; ++i) logW[i] = -50.0;
	mrpt::random::CRandomGenerator rng(3);
	REQUIRE(hyp.inject(parts, logW, 0.0, rng) == 50);  // no bias model: only the scans price
	int on = 0, back = 0;
	for (std::size_t i = 0; i < 50; ++i)
	{
		if (parts[i].y > 0)
		{
			++on;
			CHECK(logW[i] == Approx(-4.0));
			// Seen from the copy, its source's past is one vine back: 4 nats better.
			CHECK(parts[i].alongEvidenceBack == Approx(4.0));
			CHECK(parts[i].alongEvidenceOn == 0);
		}
		else
		{
			++back;
			CHECK(logW[i] == Approx(1.0));
			CHECK(parts[i].alongEvidenceOn == Approx(-1.0));
			CHECK(parts[i].alongEvidenceBack == 0);
		}
	}
	CHECK(on > 10);
	CHECK(back > 10);
	for (std::size_t i = 50; i < 100; ++i) CHECK(logW[i] == 0);  // the sources are untouched
}

TEST_CASE("Aliasing copies: the shifted pasts' evidence is the track's, per vine, faded with the bias mean's memory", "[localization]")
{
	spf::THypothesisOptions opt;
	spf::AliasingHypotheses hyp(opt, kShifts);	// one vine: (0, 1.1)
	// Three particles: on the track's vine, one vine on (y + 1.1, a little off), two vines back
	// (taken as one back: the scores reach two vines either way of the track).
	std::vector<spf::VineyardParticle> parts(3);
	parts[0].y = 0.05;
	parts[1].y = 1.1 + 0.3;
	parts[2].y = -2.2;
	parts[1].x = 0.4;  // across the rows does not matter
	// The scan at the track moved by -2, -1, 0, +1, +2 vines.
	const spf::AliasingHypotheses::ModeScores scores{-9.0, -4.0, -1.0, -3.0, -2.0};
	const std::vector<double> weight{1.0, 0.5, 1.0};
	hyp.addShiftEvidence(parts, {0, 0}, scores, weight, 1.0);
	CHECK(parts[0].alongEvidenceOn == Approx(-2.0));   // -3 - (-1)
	CHECK(parts[0].alongEvidenceBack == Approx(-3.0));	// -4 - (-1)
	CHECK(parts[1].alongEvidenceOn == Approx(0.5 * 1.0));  // (-2 - (-3)) / 2
	CHECK(parts[1].alongEvidenceBack == Approx(0.5 * 2.0));	 // (-1 - (-3)) / 2
	CHECK(parts[2].alongEvidenceOn == Approx(3.0));	 // -1 - (-4)
	CHECK(parts[2].alongEvidenceBack == Approx(-5.0));	// -9 - (-4)
	// The next scan: the memory first fades.
	hyp.addShiftEvidence(parts, {0, 0}, scores, weight, 0.25);
	CHECK(parts[0].alongEvidenceOn == Approx(-0.5 - 2.0));
	CHECK(parts[2].alongEvidenceBack == Approx(-1.25 - 5.0));
	// Off when no copies are made: nothing to pay for.
	opt.fraction = 0;
	CHECK_FALSE(spf::AliasingHypotheses(opt, kShifts).makesCopies());
	CHECK_FALSE(spf::AliasingHypotheses(spf::THypothesisOptions{}, spf::AliasingShifts{}).makesCopies());
}
