#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "SimTestWorlds.h"
#include "libspf/sim/GpsSim.h"

using namespace spf::sim;

namespace
{
// Fixes along a straight drive, read back through the GPS observation the rawlog carries.
struct Residuals
{
	std::vector<double> e, n;
	int fixes = 0;
	std::vector<double> sigma;
};

Residuals collect(const GpsParams& p, int frames, double rate, std::uint64_t seed)
{
	const Site site = test::siteWithLandmarks({{0, 0}});
	GpsSim gps(p, seed, site);
	Residuals r;
	for (int i = 0; i < frames; ++i)
	{
		TruthSample s;
		s.t = i / rate;
		s.x = 0.5 * s.t;
		s.y = 3.0;
		s.yaw = 0.3;
		const auto stamp = mrpt::Clock::fromDouble(1e9 + s.t);
		const auto fix = gps.step(i, s, stamp);
		if (!fix) continue;
		++r.fixes;
		const auto obs = spf::makeGpsObservation(fix->fix);
		const auto back = spf::readGpsFix(*obs, 1.0);
		REQUIRE(back);
		const auto local = site.origin.toLocal(back->position);
		double ax, ay;
		gps.antenna(s, ax, ay);
		r.e.push_back(local.x - ax);
		r.n.push_back(local.y - ay);
		r.sigma.push_back(back->sigma_m);
	}
	return r;
}

double rms(const std::vector<double>& v)
{
	double s = 0;
	for (double x : v) s += x * x;
	return std::sqrt(s / v.size());
}
}  // namespace

TEST_CASE("GpsSim: iid CEP noise has the configured circular error probable", "[sim]")
{
	GpsParams p;
	p.model = "iid:2.0";
	p.x = 0.3;	// antenna offset: residuals are taken against the antenna, not the base
	const Residuals r = collect(p, 20000, 3.4, 11);
	REQUIRE(r.fixes == 20000);
	std::vector<double> radial;
	for (std::size_t i = 0; i < r.e.size(); ++i) radial.push_back(std::hypot(r.e[i], r.n[i]));
	std::nth_element(radial.begin(), radial.begin() + radial.size() / 2, radial.end());
	CHECK(radial[radial.size() / 2] == Approx(2.0).margin(0.05));
	CHECK(rms(r.e) == Approx(2.0 / 1.1774).epsilon(0.03));
	CHECK(r.sigma.front() == Approx(2.0 / 1.1774).epsilon(0.01));
}

TEST_CASE("GpsSim: Gauss-Markov model without outliers has white + bias spread and a correlated bias", "[sim]")
{
	GpsParams p;
	p.model = "gm:white=0.5,bias=1.0,tau=30,outlier_rate=0";
	const double rate = 2.0;
	const Residuals r = collect(p, 60000, rate, 22);
	// Per-axis spread: sqrt(white^2 + bias^2).
	CHECK(rms(r.e) == Approx(std::sqrt(1.25)).epsilon(0.06));
	CHECK(rms(r.n) == Approx(std::sqrt(1.25)).epsilon(0.06));
	// Autocorrelation at lag tau is bias^2 e^-1 / total variance.
	const int lag = static_cast<int>(30 * rate);
	double c = 0, v = 0;
	for (std::size_t i = 0; i + lag < r.e.size(); ++i) c += r.e[i] * r.e[i + lag];
	for (double x : r.e) v += x * x;
	const double rho = (c / (r.e.size() - lag)) / (v / r.e.size());
	CHECK(rho == Approx(std::exp(-1.0) * 1.0 / 1.25).margin(0.08));
}

TEST_CASE("GpsSim: outages give no fix, offsets shift the fix across the rows", "[sim]")
{
	GpsParams p;
	p.model = "none";
	p.outages.push_back({10.0, 5.0});
	p.offsets.push_back({20.0, 10.0, 0.0, 2.5});
	const Site site = test::siteWithLandmarks({{0, 0}});  // across = +x (frame n)
	GpsSim gps(p, 1, site);
	int inOutage = 0;
	for (int i = 0; i < 400; ++i)
	{
		TruthSample s;
		s.t = i * 0.1;
		const auto fix = gps.step(i, s, mrpt::Clock::fromDouble(1e9 + s.t));
		const bool outage = s.t >= 10.0 && s.t < 15.0;
		CHECK(fix.has_value() == !outage);
		if (!fix)
		{
			++inOutage;
			continue;
		}
		const bool offset = s.t >= 20.0 && s.t < 30.0;
		CHECK(fix->east == Approx(offset ? 2.5 : 0.0).margin(1e-9));
		CHECK(fix->north == Approx(0.0).margin(1e-9));
	}
	CHECK(inOutage == 50);
}

TEST_CASE("GpsSim: the importer's model spec, outliers at their rate, a fix every N-th frame", "[sim]")
{
	// The same spec string `spf import --gps-noise` takes gives the same noise parameters.
	GpsParams p;
	p.model = "gm:white=0.4,bias=0.3,tau=20,outlier_rate=0.05,outlier_scale=6";
	p.every = 3;
	const Site site = test::siteWithLandmarks({{0, 0}});
	GpsSim gps(p, 33, site);
	const spf::GpsNoiseParams expected = spf::parseGpsNoiseSpec(p.model);
	CHECK(gps.noise().describe() == expected.describe());
	// The same seed and timestamps give the importer's noise sample for sample.
	spf::GpsNoiseModel reference(expected, 33);
	int fixes = 0, outliers = 0, frames = 30000;
	for (int i = 0; i < frames; ++i)
	{
		TruthSample s;
		s.t = i / 3.4;
		s.x = 0.2 * s.t;
		const auto fix = gps.step(i, s, mrpt::Clock::fromDouble(1e9 + s.t));
		CHECK(fix.has_value() == (i % 3 == 0));
		if (!fix) continue;
		++fixes;
		outliers += fix->outlier;
		const spf::GpsNoiseSample ref = reference.sample(s.t);
		CHECK(fix->east - fix->trueEast == Approx(ref.east).margin(1e-9));
		CHECK(fix->north - fix->trueNorth == Approx(ref.north).margin(1e-9));
		CHECK(fix->outlier == ref.outlier);
		// The stated accuracy is the model's (a receiver does not know about its outliers).
		CHECK(fix->fix.sigma_m == Approx(std::sqrt(0.4 * 0.4 + 0.3 * 0.3)));
	}
	CHECK(fixes == frames / 3);
	CHECK(static_cast<double>(outliers) / fixes == Approx(0.05).margin(0.008));
}
