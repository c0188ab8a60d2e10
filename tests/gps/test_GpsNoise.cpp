#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "libspf/core/Error.h"
#include "libspf/gps/GpsNoise.h"
#include "tests/support/Autocorrelation.h"

using spf::GpsNoiseModel;
using spf::GpsNoiseParams;
using spf::parseGpsNoiseSpec;
using spf::test::autocorrelation;

namespace
{
double variance(const std::vector<double>& x)
{
	double s = 0;
	for (double v : x) s += v * v;
	return s / double(x.size());
}
}  // namespace

TEST_CASE("GPS noise: spec parsing", "[gps]")
{
	auto none = parseGpsNoiseSpec("none");
	CHECK(none.kind == GpsNoiseParams::Kind::None);
	CHECK(none.effectiveStatedSigma() == Approx(0.05));

	auto iid = parseGpsNoiseSpec("iid:2.0");
	CHECK(iid.kind == GpsNoiseParams::Kind::Iid);
	CHECK(iid.iidSigma == Approx(2.0 / 1.1774).epsilon(1e-4));
	CHECK(iid.effectiveStatedSigma() == Approx(iid.iidSigma));

	auto gm = parseGpsNoiseSpec("gm");
	CHECK(gm.kind == GpsNoiseParams::Kind::GaussMarkov);
	CHECK(gm.whiteSigma == 1.0);
	CHECK(gm.biasSigma == 1.0);
	CHECK(gm.biasTau == 30.0);
	CHECK(gm.outlierRate == 0.005);
	CHECK(gm.outlierDof == 3.0);
	CHECK(gm.outlierScale == 4.0);
	CHECK(gm.effectiveStatedSigma() == Approx(std::sqrt(2.0)));

	auto custom = parseGpsNoiseSpec("gm:white=0.5,bias=2,tau=10,outlier_rate=0.01,outlier_dof=5,outlier_scale=3,stated=1.5");
	CHECK(custom.whiteSigma == 0.5);
	CHECK(custom.biasSigma == 2.0);
	CHECK(custom.biasTau == 10.0);
	CHECK(custom.outlierRate == 0.01);
	CHECK(custom.outlierDof == 5.0);
	CHECK(custom.outlierScale == 3.0);
	CHECK(custom.effectiveStatedSigma() == 1.5);
	// describe() round-trips through the parser.
	auto again = parseGpsNoiseSpec(custom.describe());
	CHECK(again.biasTau == 10.0);
	CHECK(again.effectiveStatedSigma() == 1.5);

	CHECK_THROWS_AS(parseGpsNoiseSpec("gauss"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("iid"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("iid:abc"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("iid:-1"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("iid:nan"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("gm:tau=0"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("gm:outlier_rate=2"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("gm:speed=3"), spf::Error);
	CHECK_THROWS_AS(parseGpsNoiseSpec("none:white=1"), spf::Error);
}

TEST_CASE("GPS noise: none leaves the fix unchanged", "[gps]")
{
	GpsNoiseModel m(parseGpsNoiseSpec("none"), 1);
	for (int i = 0; i < 100; ++i)
	{
		const auto s = m.sample(i * 0.3);
		CHECK(s.east == 0.0);
		CHECK(s.north == 0.0);
		CHECK(s.statedSigma == Approx(0.05));
	}
}

TEST_CASE("GPS noise: the measured CEP of iid:2.0 is 2.0 m", "[gps]")
{
	// 100000 fixes: the standard error of the sample median radius is ~0.005 m, so 0.1 m is
	// a generous bound that a wrong sigma (e.g. CEP used as sigma: median 2.35 m) still fails.
	GpsNoiseModel m(parseGpsNoiseSpec("iid:2.0"), 42);
	std::vector<double> r;
	double sumE = 0, sumE2 = 0;
	const int n = 100000;
	for (int i = 0; i < n; ++i)
	{
		const auto s = m.sample(i / 3.4);
		r.push_back(std::hypot(s.east, s.north));
		sumE += s.east;
		sumE2 += s.east * s.east;
	}
	std::nth_element(r.begin(), r.begin() + n / 2, r.end());
	CHECK(r[n / 2] == Approx(2.0).margin(0.1));
	CHECK(std::sqrt(sumE2 / n) == Approx(2.0 / 1.1774).margin(0.03));
	CHECK(std::abs(sumE / n) < 0.03);
}

TEST_CASE("GPS noise: the Gauss-Markov bias has autocorrelation exp(-lag/tau)", "[gps]")
{
	auto p = parseGpsNoiseSpec("gm");
	SECTION("many small steps: lag of tau = 30 samples at dt = 1 s")
	{
		GpsNoiseModel m(p, 7);
		std::vector<double> be, bn;
		const int n = 200000;
		for (int i = 0; i < n; ++i)
		{
			const auto s = m.sample(double(i));
			be.push_back(s.biasEast);
			bn.push_back(s.biasNorth);
		}
		// Bartlett: var(r_k) of an AR(1) with phi = exp(-1/30) at k = 30 is about 18 / n,
		// i.e. a standard error of 0.0095 at n = 200000; 0.04 is ~4 standard errors.
		CHECK(autocorrelation(be, 30) == Approx(std::exp(-1.0)).margin(0.04));
		CHECK(autocorrelation(bn, 30) == Approx(std::exp(-1.0)).margin(0.04));
		CHECK(autocorrelation(be, 60) == Approx(std::exp(-2.0)).margin(0.04));
		// Stationary variance sigma_b^2 = 1 (standard error ~ sqrt(2 * 30 / n) ~ 0.017 relative).
		CHECK(variance(be) == Approx(1.0).margin(0.08));
	}
	SECTION("exact for any dt: one step of dt = tau has correlation exp(-1)")
	{
		GpsNoiseModel m(p, 8);
		std::vector<double> be;
		const int n = 40000;  // independent-ish pairs: standard error ~ (1 - e^-2) / sqrt(n) = 0.004
		for (int i = 0; i < n; ++i) be.push_back(m.sample(30.0 * i).biasEast);
		CHECK(autocorrelation(be, 1) == Approx(std::exp(-1.0)).margin(0.03));
		CHECK(variance(be) == Approx(1.0).margin(0.05));
	}
	SECTION("irregular steps give the same statistics as the regular ones")
	{
		GpsNoiseModel m(p, 9);
		// Alternate dt = 0.1 s and 29.9 s: pairs 30 s apart are e^-1 correlated only if each
		// step is discretised exactly.
		std::vector<double> at30;
		double t = 0;
		for (int i = 0; i < 40000; ++i)
		{
			at30.push_back(m.sample(t).biasEast);
			m.sample(t + 0.1);
			t += 30.0;
		}
		CHECK(autocorrelation(at30, 1) == Approx(std::exp(-1.0)).margin(0.03));
		CHECK(variance(at30) == Approx(1.0).margin(0.05));
	}
	SECTION("dt = 0 keeps the bias")
	{
		GpsNoiseModel m(p, 10);
		const auto a = m.sample(5.0);
		const auto b = m.sample(5.0);
		CHECK(a.biasEast == b.biasEast);
		CHECK(a.biasNorth == b.biasNorth);
		CHECK_THROWS_AS(m.sample(4.0), spf::Error);
	}
}

TEST_CASE("GPS noise: gm white part and outlier rate", "[gps]")
{
	auto p = parseGpsNoiseSpec("gm");
	GpsNoiseModel m(p, 11);
	const int n = 200000;
	int outliers = 0;
	std::vector<double> white;
	double maxOutlier = 0;
	for (int i = 0; i < n; ++i)
	{
		const auto s = m.sample(i / 3.4);
		if (s.outlier)
		{
			++outliers;
			maxOutlier = std::max(maxOutlier, std::hypot(s.east - s.biasEast, s.north - s.biasNorth));
		}
		else
			white.push_back(s.east - s.biasEast);
	}
	// Binomial(200000, 0.005): mean 1000, sd 31.5; +-130 is ~4 sd.
	CHECK(outliers == Approx(1000).margin(130));
	CHECK(std::sqrt(variance(white)) == Approx(1.0).margin(0.02));
	// Student-t with scale 4 m: among ~1000 outliers some exceed 15 m.
	CHECK(maxOutlier > 15.0);

	auto noOut = parseGpsNoiseSpec("gm:outlier_rate=0");
	GpsNoiseModel m0(noOut, 11);
	for (int i = 0; i < 10000; ++i) CHECK_FALSE(m0.sample(i).outlier);
}

TEST_CASE("GPS noise: deterministic per seed", "[gps]")
{
	for (const char* spec : {"iid:2.0", "gm"})
	{
		GpsNoiseModel a(parseGpsNoiseSpec(spec), 123), b(parseGpsNoiseSpec(spec), 123),
			c(parseGpsNoiseSpec(spec), 124);
		bool anyDifferent = false;
		for (int i = 0; i < 1000; ++i)
		{
			const auto sa = a.sample(i * 0.29), sb = b.sample(i * 0.29), sc = c.sample(i * 0.29);
			CHECK(sa.east == sb.east);
			CHECK(sa.north == sb.north);
			if (sa.east != sc.east) anyDifferent = true;
		}
		CHECK(anyDifferent);
	}
}
