#include <catch2/catch.hpp>

#include <mrpt/config/CConfigFileMemory.h>

#include <cmath>
#include <limits>

#include "libspf/core/Error.h"
#include "libspf/likelihood/SemanticLikelihood.h"
#include "libspf/geometry/LandmarkIndex.h"

using spf::CObservationSemanticScan;
using spf::LandmarkClass;
using spf::LikelihoodBreakdown;
using spf::semanticLogLikelihood;
using spf::TSemanticLikelihoodOptions;
using mrpt::poses::CPose2D;

namespace
{
// A pole wall 2 m ahead (x = 2) and a trunk wall 2 m behind (x = -2) of the origin; nothing
// to the sides within 5 m.
const std::vector<spf::Wall> kWalls = {{2, -1, 2, 1, LandmarkClass::Pole, 0},
									   {-2, -1, -2, 1, LandmarkClass::Trunk, 1}};
const spf::WallIndex kIndex(kWalls);
const spf::GeoOrigin kOrigin(53.268, -0.5245, 10.0);

// With the default sigma_obs = 0.05 m: 1 / (2 sigma^2) = 200.
constexpr double kInv2s2 = 200.0;
constexpr double kPenalty = -16.0 * kInv2s2;  // lambda = 4 m: -3200

CObservationSemanticScan scan(std::vector<spf::SemanticBeam> beams)
{
	CObservationSemanticScan s;
	s.beams = std::move(beams);
	return s;
}

double eval(const CObservationSemanticScan& s, const TSemanticLikelihoodOptions& o = {},
			const CPose2D& pose = CPose2D(0, 0, 0), LikelihoodBreakdown* b = nullptr)
{
	return semanticLogLikelihood(kIndex, o, kOrigin, s, pose, b);
}

void addGps(CObservationSemanticScan& s, double east, double north, double sigma)
{
	s.hasGps = true;
	s.gps = kOrigin.toGeodetic({east, north, 0.0});
	s.gpsSigma = sigma;
}
}  // namespace

TEST_CASE("Likelihood: correct hit is Gaussian in the range error", "[likelihood]")
{
	LikelihoodBreakdown b;
	const double v = eval(scan({{2.1f, 0.0f, LandmarkClass::Pole}}), {}, CPose2D(0, 0, 0), &b);
	const double dr = double(2.1f) - 2.0;
	CHECK(v == Approx(-dr * dr * kInv2s2 * 1.0).epsilon(1e-9));	 // pole weight 1
	CHECK(v == Approx(-2.0).epsilon(1e-5));
	CHECK(b.correctHits == 1);
	CHECK(b.nSem == 1);
	CHECK(b.beamsUsed == 1);
	CHECK(b.wrongHits + b.misses + b.backgroundHits + b.backgroundMisses == 0);
	CHECK_FALSE(b.gpsUsed);

	// Trunk beam on the trunk wall behind: weight 0.7.
	const double t = eval(scan({{1.8f, float(M_PI), LandmarkClass::Trunk}}));
	const double dt = double(1.8f) - 2.0;
	CHECK(t == Approx(-dt * dt * kInv2s2 * 0.7).epsilon(1e-6));
}

TEST_CASE("Likelihood: wrong class and miss penalties", "[likelihood]")
{
	LikelihoodBreakdown b;
	// A trunk beam hitting the pole wall: -lambda_h^2 / (2 sigma^2) * w_trunk.
	double v = eval(scan({{2.0f, 0.0f, LandmarkClass::Trunk}}), {}, CPose2D(0, 0, 0), &b);
	CHECK(v == Approx(kPenalty * 0.7));
	CHECK(b.wrongHits == 1);
	CHECK(b.nSem == 0);

	// A pole beam to the side, where there is no wall: -lambda_m^2 / (2 sigma^2) * w_pole.
	v = eval(scan({{2.0f, float(M_PI / 2), LandmarkClass::Pole}}), {}, CPose2D(0, 0, 0), &b);
	CHECK(v == Approx(kPenalty * 1.0));
	CHECK(b.misses == 1);

	// The penalties follow lambda_h and lambda_m separately.
	TSemanticLikelihoodOptions o;
	o.lambda_h = 1.0;
	o.lambda_m = 2.0;
	CHECK(eval(scan({{2.0f, 0.0f, LandmarkClass::Trunk}}), o) == Approx(-1.0 * kInv2s2 * 0.7));
	CHECK(eval(scan({{2.0f, 1.5f, LandmarkClass::Pole}}), o) == Approx(-4.0 * kInv2s2));
}

TEST_CASE("Likelihood: background beams only hit or miss", "[likelihood]")
{
	LikelihoodBreakdown b;
	// Background beams on a pole wall and on a trunk wall: both hits (range error).
	double v = eval(scan({{1.9f, 0.0f, LandmarkClass::Background}}), {}, CPose2D(0, 0, 0), &b);
	double d = double(1.9f) - 2.0;
	CHECK(v == Approx(-d * d * kInv2s2 * 0.2).epsilon(1e-6));
	CHECK(b.backgroundHits == 1);
	CHECK(b.nSem == 0);	 // background hits are not semantic hits
	v = eval(scan({{2.05f, float(M_PI), LandmarkClass::Background}}));
	d = double(2.05f) - 2.0;
	CHECK(v == Approx(-d * d * kInv2s2 * 0.2).epsilon(1e-6));

	v = eval(scan({{3.0f, -float(M_PI / 2), LandmarkClass::Background}}), {}, CPose2D(0, 0, 0), &b);
	CHECK(v == Approx(kPenalty * 0.2));
	CHECK(b.backgroundMisses == 1);
}

TEST_CASE("Likelihood: weighted mean over the beams used", "[likelihood]")
{
	const auto s = scan({{2.0f, 0.0f, LandmarkClass::Pole},	 // correct, dr = 0
						 {2.0f, 0.0f, LandmarkClass::Trunk},  // wrong: 0.7 * -3200
						 {2.0f, 1.5f, LandmarkClass::Pole},	 // miss: 1.0 * -3200
						 {3.0f, -1.5f, LandmarkClass::Background},	// bg miss: 0.2 * -3200
						 {4.9f, 0.0f, LandmarkClass::Pole}});  // correct, dr = 2.9
	LikelihoodBreakdown b;
	const double v = eval(s, {}, CPose2D(0, 0, 0), &b);
	const double dr = double(4.9f) - 2.0;
	const double expected = (0 + 0.7 * kPenalty + kPenalty + 0.2 * kPenalty - dr * dr * kInv2s2) / 5;
	CHECK(v == Approx(expected).epsilon(1e-9));
	CHECK(b.beamsUsed == 5);
	CHECK(b.correctHits == 2);
	CHECK(b.wrongHits == 1);
	CHECK(b.misses == 1);
	CHECK(b.backgroundMisses == 1);
	CHECK(b.logPObs == v);

	// Class weights: halving the pole weight changes exactly the pole terms.
	TSemanticLikelihoodOptions o;
	o.weight_pole = 0.5;
	const double w = eval(s, o);
	CHECK(w == Approx((0 + 0.7 * kPenalty + 0.5 * kPenalty + 0.2 * kPenalty -
					   0.5 * dr * dr * kInv2s2) / 5).epsilon(1e-9));
	// The default weights order poles > trunks > background.
	const TSemanticLikelihoodOptions def;
	CHECK(def.weight_pole > def.weight_trunk);
	CHECK(def.weight_trunk > def.weight_background);
}

TEST_CASE("Likelihood: background off, beams beyond range, bad beams", "[likelihood]")
{
	TSemanticLikelihoodOptions o;
	o.use_background = false;
	LikelihoodBreakdown b;
	const auto s = scan({{2.0f, 0.0f, LandmarkClass::Pole},
						 {3.0f, -1.5f, LandmarkClass::Background},
						 {1.0f, 0.3f, LandmarkClass::Background}});
	CHECK(eval(s, o, CPose2D(0, 0, 0), &b) == Approx(0.0).margin(1e-12));
	CHECK(b.beamsUsed == 1);
	CHECK(b.backgroundMisses + b.backgroundHits == 0);
	// With background: the beam at 0.3 rad hits the pole wall at 2 / cos(0.3) m.
	const double dr = 2.0 / std::cos(double(0.3f)) - 1.0;
	CHECK(eval(s) == Approx((0.2 * kPenalty - 0.2 * dr * dr * kInv2s2) / 3).epsilon(1e-9));

	// Beyond max_range (5 m by default) or beyond the scan's own maxRange: not used.
	auto far = scan({{6.0f, 0.0f, LandmarkClass::Pole}, {2.0f, 0.0f, LandmarkClass::Pole}});
	CHECK(eval(far, {}, CPose2D(0, 0, 0), &b) == Approx(0.0).margin(1e-12));
	CHECK(b.beamsUsed == 1);
	far.maxRange = 1.5f;  // now the wall at 2 m is out of reach too
	CHECK(eval(far, {}, CPose2D(0, 0, 0), &b) == 0.0);
	CHECK(b.beamsUsed == 0);

	const auto bad = scan({{std::nanf(""), 0.0f, LandmarkClass::Pole},
						   {2.0f, std::nanf(""), LandmarkClass::Pole},
						   {-1.0f, 0.0f, LandmarkClass::Pole}});
	CHECK(eval(bad, {}, CPose2D(0, 0, 0), &b) == 0.0);
	CHECK(b.beamsUsed == 0);
}

TEST_CASE("Likelihood: beams are cast from robot pose (+) sensor pose", "[likelihood]")
{
	auto s = scan({{1.5f, 0.0f, LandmarkClass::Pole}});
	s.sensorPose = mrpt::poses::CPose3D(0.5, 0.0, 0.3, 0.0, 0.0, 0.0);
	CHECK(eval(s) == Approx(0.0).margin(1e-9));	 // 2 m - 0.5 m offset = 1.5 m

	// Sensor 1 m to the robot's left, yawed -90 deg. Robot at (2, -3) facing north: the sensor
	// is at (1, -3) facing east, and its ray passes below the pole wall (y in [-1, 1]): a miss.
	s.beams = {{1.0f, 0.0f, LandmarkClass::Pole}};
	s.sensorPose = mrpt::poses::CPose3D(0.0, 1.0, 0.0, -M_PI / 2, 0.0, 0.0);
	LikelihoodBreakdown b;
	CHECK(eval(s, {}, CPose2D(2, -3, M_PI / 2), &b) == Approx(kPenalty));
	CHECK(b.misses == 1);
	// Robot at (2, 0) facing north: the sensor at (1, 0) facing east sees the wall at 1 m.
	CHECK(eval(s, {}, CPose2D(2, 0, M_PI / 2), &b) == Approx(0.0).margin(1e-9));
	CHECK(b.correctHits == 1);
}

TEST_CASE("Likelihood: GPS term and alpha from N_sem", "[likelihood]")
{
	// A GPS fix 3 m east and 4 m north of the robot, sigma 2 m: log p_gps = -25 / 8.
	const double logGps = -25.0 / 8.0;
	for (int nSem : {0, 4, 100})
	{
		std::vector<spf::SemanticBeam> beams(std::size_t(nSem), {2.1f, 0.0f, LandmarkClass::Pole});
		beams.push_back({2.0f, 1.5f, LandmarkClass::Pole});	 // one miss
		auto s = scan(beams);
		addGps(s, 3.0, 4.0, 2.0);
		LikelihoodBreakdown b;
		const double v = eval(s, {}, CPose2D(0, 0, 0), &b);
		const double dr = double(2.1f) - 2.0;
		const double logObs = (nSem * -dr * dr * kInv2s2 + kPenalty) / (nSem + 1);
		const double alpha = nSem == 0 ? 0.95 : nSem == 4 ? 0.5 : 0.05;	// 1/(1+N/4) clamped
		INFO("N_sem = " << nSem);
		CHECK(b.nSem == nSem);
		CHECK(b.gpsUsed);
		CHECK(b.alpha == Approx(alpha));
		CHECK(b.logPGps == Approx(logGps).epsilon(1e-9));
		CHECK(b.logPObs == Approx(logObs).epsilon(1e-9));
		CHECK(v == Approx((1 - alpha) * logObs + alpha * logGps).epsilon(1e-9));
	}
	// Unclamped alpha between the limits: N_sem = 12 -> 1 / (1 + 3) = 0.25.
	auto s = scan(std::vector<spf::SemanticBeam>(12, {2.0f, 0.0f, LandmarkClass::Pole}));
	addGps(s, 3.0, 4.0, 2.0);
	LikelihoodBreakdown b;
	eval(s, {}, CPose2D(0, 0, 0), &b);
	CHECK(b.alpha == Approx(0.25));

	// Alpha is per particle: a particle that sees the wall gets a lower GPS weight than
	// one that does not, for the same scan.
	eval(s, {}, CPose2D(0, 5, 0), &b);	// off the wall's extent: all misses
	CHECK(b.nSem == 0);
	CHECK(b.alpha == Approx(0.95));
	CHECK(b.logPGps == Approx(-(9.0 + 1.0) / 8.0).epsilon(1e-9));
}

TEST_CASE("Likelihood: GPS options", "[likelihood]")
{
	auto s = scan({{2.0f, 0.0f, LandmarkClass::Pole}});	 // N_sem = 1: alpha = 0.8
	addGps(s, 3.0, 4.0, 2.0);
	TSemanticLikelihoodOptions o;
	LikelihoodBreakdown b;
	o.gps_sigma = 1.0;	// override the fix's sigma
	eval(s, o, CPose2D(0, 0, 0), &b);
	CHECK(b.logPGps == Approx(-12.5).epsilon(1e-9));
	CHECK(b.alpha == Approx(0.8));
	CHECK(b.total == Approx(0.8 * -12.5).epsilon(1e-9));

	o = {};
	o.adaptive_alpha = false;
	o.static_alpha = 0.3;
	eval(s, o, CPose2D(0, 0, 0), &b);
	CHECK(b.alpha == 0.3);

	o = {};
	o.use_gps = false;
	CHECK(eval(s, o, CPose2D(0, 0, 0), &b) == Approx(0.0).margin(1e-9));
	CHECK_FALSE(b.gpsUsed);

	// Outlier cap: the fix is 5 sigma away (z^2 = 25 with gps_sigma 1); capped at k = 3 it
	// costs -9/2 instead of -25/2, and a fix inside the cap is untouched.
	o = {};
	o.gps_sigma = 1.0;
	o.gps_outlier_k = 3.0;
	eval(s, o, CPose2D(0, 0, 0), &b);
	CHECK(b.logPGps == Approx(-4.5).epsilon(1e-12));
	eval(s, o, CPose2D(2.0, 3.0, 0), &b);	 // 1.414 sigma from the fix
	CHECK(b.logPGps == Approx(-1.0).epsilon(1e-9));
	o.gps_outlier_k = -1;
	CHECK_THROWS_AS(o.validate(), spf::Error);

	s.gpsSigma = 0;	 // a fix without a usable sigma and no override: no GPS term
	eval(s, {}, CPose2D(0, 0, 0), &b);
	CHECK_FALSE(b.gpsUsed);
}

TEST_CASE("Likelihood: always finite", "[likelihood]")
{
	LikelihoodBreakdown b;
	const CObservationSemanticScan empty;
	CHECK(eval(empty, {}, CPose2D(0, 0, 0), &b) == 0.0);
	CHECK(b.beamsUsed == 0);

	auto withGps = empty;
	addGps(withGps, 3.0, 4.0, 2.0);
	CHECK(eval(withGps) == Approx(0.95 * -25.0 / 8.0));

	CHECK(std::isfinite(eval(withGps, {}, CPose2D(std::nan(""), 0, 0))));
	CHECK(eval(withGps, {}, CPose2D(0, std::nan(""), 0)) == spf::kUnusablePoseLogLikelihood);
	CHECK(std::isfinite(eval(withGps, {}, CPose2D(1e300, -1e300, 0))));

	// An empty map: every semantic beam is a miss.
	const spf::WallIndex none;
	const auto s = scan({{2.0f, 0.0f, LandmarkClass::Pole}});
	CHECK(semanticLogLikelihood(none, {}, kOrigin, s, CPose2D(0, 0, 0)) == Approx(kPenalty));
}

TEST_CASE("Likelihood options: ini round trip and validation", "[likelihood]")
{
	TSemanticLikelihoodOptions o;
	o.sigma_obs = 0.1;
	o.lambda_h = 3;
	o.lambda_m = 2.5;
	o.max_range = 4;
	o.weight_pole = 0.9;
	o.weight_trunk = 0.6;
	o.weight_background = 0.1;
	o.use_background = false;
	o.use_gps = false;
	o.gps_sigma = 1.5;
	o.alpha_K = 6;
	o.alpha_min = 0.1;
	o.alpha_max = 0.9;
	o.adaptive_alpha = false;
	o.static_alpha = 0.4;
	o.gps_outlier_k = 3.5;
	mrpt::config::CConfigFileMemory ini;
	o.saveToConfigFile(ini, "lik");
	// Read back through the text, as from a file (MRPT's in-memory ini does not find keys it
	// wrote itself with padding and comments).
	const mrpt::config::CConfigFileMemory reread(ini.getContent());
	TSemanticLikelihoodOptions r;
	REQUIRE(r != o);
	r.loadFromConfigFile(reread, "lik");
	INFO(ini.getContent());
	CHECK(r == o);

	// Missing keys keep the defaults.
	mrpt::config::CConfigFileMemory partial;
	partial.write("lik", "lambda_h", 2.0);
	TSemanticLikelihoodOptions p;
	p.loadFromConfigFile(partial, "lik");
	CHECK(p.lambda_h == 2.0);
	CHECK(p.sigma_obs == 0.05);
	CHECK(p.lambda_m == 4.0);
	CHECK(p.max_range == 5.0);

	mrpt::config::CConfigFileMemory bad;
	bad.write("lik", "sigma_obs", 0.0);
	TSemanticLikelihoodOptions q;
	CHECK_THROWS_WITH(q.loadFromConfigFile(bad, "lik"),
					  Catch::Contains("sigma_obs") && Catch::Contains("[lik]"));
	TSemanticLikelihoodOptions q2;
	q2.alpha_min = 0.9;
	q2.alpha_max = 0.1;
	CHECK_THROWS_AS(eval(scan({}), q2), spf::Error);
}

// A row of landmarks along x, 1 m apart, a post every fourth: a robot one spacing along
// sees every detected trunk on a surveyed trunk. Class-blind matching cannot tell that pose
// from the true one; matching by class can (the detected posts land on trunks).
TEST_CASE("Likelihood: point landmarks matched by class break the vine-spacing aliasing", "[likelihood]")
{
	std::vector<spf::Landmark> row;
	for (int i = 0; i <= 12; ++i)
		row.push_back({double(i), 1.0, i % 4 == 0 ? LandmarkClass::Pole : LandmarkClass::Trunk, 0, std::to_string(i)});
	const spf::LandmarkIndex landmarks(row);
	CObservationSemanticScan s;
	for (int i = 2; i <= 9; ++i)  // the robot at x = 0 sees landmarks 2..9 (posts at 4 and 8)
		s.landmarks.push_back({float(i), 1.0f, row[i].cls});
	TSemanticLikelihoodOptions o;
	o.landmark_weight = 1.0;
	auto at = [&](double x, bool byClass) {
		o.landmark_match_class = byClass;
		LikelihoodBreakdown b;
		semanticLogLikelihood(kIndex, o, kOrigin, s, CPose2D(x, 0, 0), &b, &landmarks);
		CHECK(b.landmarksUsed == 8);
		return b.logPLandmarks;
	};
	CHECK(at(0, false) == 0.0);
	CHECK(at(1, false) == 0.0);	 // aliased: every detection on some landmark
	CHECK(at(0, true) == 0.0);
	const double gate2 = o.landmark_gate * o.landmark_gate;
	// One spacing along: the two posts land on trunks and two trunks on posts, each beyond the
	// gate from any landmark of its class.
	CHECK(at(1, true) == Approx(-4 * gate2 / (2 * o.landmark_sigma * o.landmark_sigma * 8)));
	CHECK(at(0.1, true) > at(1, true));
}

TEST_CASE("Likelihood: obs_scale multiplies log p_obs only", "[likelihood]")
{
	// One pole beam 0.1 m short of its wall and a fix 1 sigma away: the scaled semantic term
	// weighs s times as much against the same GPS term.
	auto s = scan({{1.9f, 0.0f, LandmarkClass::Pole}});
	addGps(s, 1.0, 0.0, 1.0);
	TSemanticLikelihoodOptions o;
	o.adaptive_alpha = false;
	o.static_alpha = 0.5;
	LikelihoodBreakdown plain, scaled;
	eval(s, o, CPose2D(0, 0, 0), &plain);
	REQUIRE(plain.logPObs < 0);
	o.obs_scale = 3.0;
	eval(s, o, CPose2D(0, 0, 0), &scaled);
	CHECK(scaled.logPObs == Approx(3.0 * plain.logPObs).epsilon(1e-12));
	CHECK(scaled.logPGps == plain.logPGps);
	CHECK(scaled.correctHits == plain.correctHits);
	CHECK(scaled.total == Approx(0.5 * 3.0 * plain.logPObs + 0.5 * plain.logPGps).epsilon(1e-12));
	o.obs_scale = 0;
	CHECK_THROWS_AS(o.validate(), spf::Error);
}

TEST_CASE("Likelihood: free-space beams cost only where the pose puts a wall across them", "[likelihood]")
{
	constexpr float kFree = std::numeric_limits<float>::infinity();
	TSemanticLikelihoodOptions o;
	o.range_error_cap = 0.5;
	LikelihoodBreakdown b;
	// One return on the pole wall ahead (exact: cost 0), and free beams: ahead (through the
	// wall at 2 m), to the side (nothing within 5 m), behind (through the trunk wall at 2 m).
	const auto s = scan({{2.0f, 0.0f, LandmarkClass::Pole},
						 {kFree, 0.1f, LandmarkClass::Background},
						 {kFree, float(M_PI / 2), LandmarkClass::Background},
						 {kFree, float(M_PI), LandmarkClass::Background}});
	const double v = eval(s, o, CPose2D(0, 0, 0), &b);
	// Each crossing costs omega_bg * k * min(L - r_M, cap)^2 = 0.2 * 200 * 0.25; not part of N.
	CHECK(b.beamsUsed == 1);
	CHECK(b.freeSpaceHits == 2);
	CHECK(v == Approx(2 * -0.2 * kInv2s2 * 0.25).epsilon(1e-9));

	// A wall just inside the ray length costs the rest of the ray, below the cap: a pole wall
	// 4.8 m ahead, 0.2 m short of L = 5 m (the return on it is exact).
	const spf::WallIndex farWall(std::vector<spf::Wall>{{4.8, -1, 4.8, 1, LandmarkClass::Pole, 0}});
	const auto nearEnd = scan({{4.8f, 0.0f, LandmarkClass::Pole}, {kFree, 0.0f, LandmarkClass::Background}});
	const double exactPole = double(4.8f) - 4.8;
	const double rest = 5.0 - 4.8;
	CHECK(semanticLogLikelihood(farWall, o, kOrigin, nearEnd, CPose2D(0, 0, 0), &b) ==
		  Approx(-exactPole * exactPole * kInv2s2 - 0.2 * kInv2s2 * rest * rest).epsilon(1e-6));
	CHECK(b.freeSpaceHits == 1);

	// Without background beams they are not used at all.
	o.use_background = false;
	CHECK(eval(s, o, CPose2D(0, 0, 0), &b) == Approx(0.0).margin(1e-12));
	CHECK(b.freeSpaceHits == 0);
}

TEST_CASE("Likelihood: free space tells the side of the edge row the robot is on", "[likelihood]")
{
	// Two rows of trunk walls along x, at y = 0 (the edge row) and y = 2.5. The robot drives
	// 1.25 m outside the edge row (y = -1.25): it sees the edge row on its left, the next row
	// through it, and nothing on its right (open field). A pose one row spacing in
	// (y = +1.25) explains every return with the next row and the edge row.
	const std::vector<spf::Wall> rows = {{-20, 0, 20, 0, LandmarkClass::Trunk, 0}, {-20, 2.5, 20, 2.5, LandmarkClass::Trunk, 1},
										 {-20, 5.0, 20, 5.0, LandmarkClass::Trunk, 2}};
	const spf::WallIndex index(rows);
	CObservationSemanticScan s;
	for (int i = 0; i < 72; ++i)
	{
		const double a = -M_PI + (i + 0.5) * 2 * M_PI / 72;
		const double sa = std::sin(a);
		// Returns of the true pose: walls above it (y = 0 at 1.25 m, y = 2.5 at 3.75 m).
		float r = std::numeric_limits<float>::infinity();
		if (sa > 1e-6)
		{
			const double toEdge = 1.25 / sa;
			if (toEdge <= 5.0) r = float(toEdge);
		}
		s.beams.push_back({r, float(a), LandmarkClass::Background});
	}
	TSemanticLikelihoodOptions o;
	o.range_error_cap = 0.5;
	const CPose2D truth(0, -1.25, 0), mirrored(0, 1.25, 0);
	const double withTruth = semanticLogLikelihood(index, o, kOrigin, s, truth, nullptr);
	const double withMirrored = semanticLogLikelihood(index, o, kOrigin, s, mirrored, nullptr);
	// The returns alone cannot tell the two apart ...
	CObservationSemanticScan returnsOnly;
	for (const auto& b : s.beams)
		if (std::isfinite(b.range)) returnsOnly.beams.push_back(b);
	CHECK(semanticLogLikelihood(index, o, kOrigin, returnsOnly, truth, nullptr) ==
		  Approx(semanticLogLikelihood(index, o, kOrigin, returnsOnly, mirrored, nullptr)).epsilon(1e-9));
	// ... the beams into the open field can: the pose one row in has a row across them.
	CHECK(withTruth == Approx(0.0).margin(1e-9));
	CHECK(withMirrored < withTruth - 5.0);
}

TEST_CASE("Likelihood: a batch of translated poses gives what one call per pose gives", "[likelihood]")
{
	std::vector<spf::Landmark> row;
	for (int i = -3; i <= 3; ++i)
		row.push_back({double(i) * 0.7, 1.0, i % 3 == 0 ? LandmarkClass::Pole : LandmarkClass::Trunk, 0, std::to_string(i)});
	const spf::LandmarkIndex landmarks(row);
	CObservationSemanticScan s;
	const float inf = std::numeric_limits<float>::infinity();
	for (int i = 0; i < 72; ++i)
	{
		const LandmarkClass c = i % 3 == 0 ? LandmarkClass::Pole : (i % 3 == 1 ? LandmarkClass::Trunk : LandmarkClass::Background);
		s.beams.push_back({i % 7 == 0 ? inf : 1.5f + 0.02f * float(i % 11), float(i * 5.0 * M_PI / 180.0), c});
	}
	s.landmarks.push_back({0.6f, 1.1f, LandmarkClass::Trunk});
	s.landmarks.push_back({-0.1f, 0.9f, LandmarkClass::Pole});
	s.sensorPose = mrpt::poses::CPose3D(0.3, -0.1, 0, 0.05, 0, 0);
	TSemanticLikelihoodOptions o;
	o.landmark_weight = 2.0;
	addGps(s, 0.4, -0.2, 1.5);
	const std::vector<mrpt::math::TPoint2D> moves{{0, 0}, {0.7, 0}, {-0.7, 0}, {0.05, -0.3}, {1e300 * 1e10, 0}};
	for (const CPose2D& pose : {CPose2D(0, 0, 0), CPose2D(0.2, -0.4, 0.7), CPose2D(-0.5, 0.1, -2.9)})
	{
		std::vector<double> batch(moves.size());
		spf::semanticLogLikelihoodTranslated(kIndex, o, kOrigin, s, pose, moves.data(), moves.size(), batch.data(), &landmarks);
		for (std::size_t k = 0; k < moves.size(); ++k)
		{
			const CPose2D moved(pose.x() + moves[k].x, pose.y() + moves[k].y, pose.phi());
			// The same arithmetic in the same order: equal, not merely close.
			CHECK(batch[k] == semanticLogLikelihood(kIndex, o, kOrigin, s, moved, nullptr, &landmarks));
		}
		CHECK(batch.back() == spf::kUnusablePoseLogLikelihood);
		CHECK(batch[1] != batch[0]);  // the moves do change the value
	}
}

TEST_CASE("Likelihood: a scan edited in place is scored as edited", "[likelihood]")
{
	// The beams that are cast are kept per thread between calls; an edit of the same scan
	// object (same address, same size) must be seen.
	auto s = scan({{2.0f, 0.0f, LandmarkClass::Pole}, {2.0f, float(M_PI), LandmarkClass::Trunk}});
	LikelihoodBreakdown b;
	CHECK(eval(s, {}, CPose2D(0, 0, 0), &b) == Approx(0.0).margin(1e-12));
	CHECK(b.beamsUsed == 2);
	s.beams[0].range = 6.0f;  // beyond max_range: no longer cast
	CHECK(eval(s, {}, CPose2D(0, 0, 0), &b) == Approx(0.0).margin(1e-12));
	CHECK(b.beamsUsed == 1);
	s.beams[0].range = 2.0f;
	s.beams[0].cls = LandmarkClass::Trunk;  // now a wrong-class hit on the pole wall
	const double wTrunk = TSemanticLikelihoodOptions{}.weight_trunk;
	CHECK(eval(s, {}, CPose2D(0, 0, 0), &b) == Approx(wTrunk * kPenalty / 2).epsilon(1e-12));
	CHECK(b.wrongHits == 1);
	s.beams[1].bearing = float(M_PI / 2);  // to the side: a miss
	CHECK(eval(s, {}, CPose2D(0, 0, 0), &b) == Approx(wTrunk * kPenalty).epsilon(1e-12));
	CHECK(b.misses == 1);
}
