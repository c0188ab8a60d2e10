// nav2_amcl's models as re-implemented for the AMCL baseline: the diff odometry model's noise
// against amcl's formula, MRPT's mmThrun against the same formula (it is a different model),
// the likelihood field against brute force, the KLD bound.

#include <catch2/catch.hpp>

#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/random/RandomGenerators.h>

#include <cmath>
#include <random>
#include <vector>

#include "libspf/baseline/AmclBaseline.h"
#include "libspf/baseline/AmclLikelihoodField.h"
#include "libspf/baseline/AmclMotionModel.h"

namespace
{
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

struct Moments
{
	double mean = 0, var = 0;
};
Moments moments(const std::vector<double>& v)
{
	Moments m;
	for (double x : v) m.mean += x;
	m.mean /= static_cast<double>(v.size());
	for (double x : v) m.var += (x - m.mean) * (x - m.mean);
	m.var /= static_cast<double>(v.size() - 1);
	return m;
}

// amcl's noise formula written out here, independently of the model's code:
// var(rot1) = a1 r1'^2 + a2 t^2, var(trans) = a3 t^2 + a4 (r1'^2 + r2'^2), var(rot2) = a1 r2'^2 + a2 t^2,
// r' = min(|r|, pi - |r|).
double folded(double r) { return std::min(std::abs(r), M_PI - std::abs(r)); }
}  // namespace

TEST_CASE("AMCL diff motion model: sampled noise has amcl's variances", "[baseline][amcl]")
{
	const spf::DiffMotionAlphas a{0.1, 0.2, 0.3, 0.4};	// distinct, so that a swapped alpha shows
	std::mt19937_64 rng(42);
	const int n = 200000;

	struct Case
	{
		double dx, dy, dphi;
	};
	for (const Case c : {Case{0.30, 0.05, 0.20}, Case{-0.25, 0.02, -0.10}, Case{0.20, -0.20, 0.60}})
	{
		INFO("increment " << c.dx << ", " << c.dy << ", " << c.dphi);
		const double trans = std::hypot(c.dx, c.dy), rot1 = std::atan2(c.dy, c.dx), rot2 = wrap(c.dphi - rot1);
		const auto m = spf::decomposeDiffMotion({c.dx, c.dy, c.dphi}, a);
		CHECK(m.trans == Approx(trans));
		CHECK(m.rot1 == Approx(rot1));
		CHECK(m.rot2 == Approx(rot2));
		const double r1 = folded(rot1), r2 = folded(rot2), t2 = trans * trans;
		const double vRot1 = a.alpha1 * r1 * r1 + a.alpha2 * t2;
		const double vTrans = a.alpha3 * t2 + a.alpha4 * (r1 * r1 + r2 * r2);
		const double vRot2 = a.alpha1 * r2 * r2 + a.alpha2 * t2;
		// Sample from a start pose with a heading, and recover rot1, trans, rot2 of each draw.
		const mrpt::math::TPose2D start(1.0, -2.0, 0.7);
		std::vector<double> sRot1, sTrans, sRot2;
		for (int i = 0; i < n; ++i)
		{
			mrpt::math::TPose2D p = start;
			spf::sampleDiffMotion(p, m, rng);
			const double dx = p.x - start.x, dy = p.y - start.y;
			// (rho1, t) and (rho1 + pi, -t) reach the same point: the draw is the one whose first
			// rotation is nearer rot1 (its noise is far below pi / 2 here).
			double rho1 = wrap(std::atan2(dy, dx) - start.phi), t = std::hypot(dx, dy);
			if (std::abs(wrap(rho1 - rot1)) > M_PI / 2) rho1 = wrap(rho1 + M_PI), t = -t;
			sRot1.push_back(wrap(rho1 - rot1));
			sTrans.push_back(t - trans);
			sRot2.push_back(wrap(wrap(p.phi - start.phi - rho1) - rot2));
		}
		const auto mr1 = moments(sRot1), mt = moments(sTrans), mr2 = moments(sRot2);
		CHECK(mr1.mean == Approx(0).margin(3 * std::sqrt(vRot1 / n) + 1e-4));
		CHECK(mt.mean == Approx(0).margin(3 * std::sqrt(vTrans / n) + 1e-4));
		CHECK(mr1.var == Approx(vRot1).epsilon(0.02));
		CHECK(mt.var == Approx(vTrans).epsilon(0.02));
		CHECK(mr2.var == Approx(vRot2).epsilon(0.02));
	}

	SECTION("a turn on the spot: no first rotation, the translation noise comes from the turn")
	{
		const auto m = spf::decomposeDiffMotion({0.005, 0.0, 1.0}, a);	// < 1 cm: rot1 = 0
		CHECK(m.rot1 == 0.0);
		CHECK(m.sigmaRot1 == Approx(std::sqrt(a.alpha2 * 0.005 * 0.005)));
		std::vector<double> x, phi;
		for (int i = 0; i < n; ++i)
		{
			mrpt::math::TPose2D p(0, 0, 0);
			spf::sampleDiffMotion(p, m, rng);
			x.push_back(p.x);
			phi.push_back(p.phi);
		}
		CHECK(moments(phi).var == Approx(a.alpha1 * 1.0 + a.alpha2 * 0.005 * 0.005).epsilon(0.02));
		CHECK(moments(x).var == Approx(a.alpha3 * 0.005 * 0.005 + a.alpha4 * 1.0).epsilon(0.02));
	}
}

TEST_CASE("MRPT's mmThrun is not amcl's diff model: its std grows linearly", "[baseline][amcl]")
{
	// A pure turn of 1 rad with alfa1 = 0.1 (everything else 0): amcl's rotation sigma would be
	// sqrt(0.1) = 0.32 rad; MRPT's Thrun model gives 0.1 rad (plus its small additional std).
	mrpt::obs::CActionRobotMovement2D::TMotionModelOptions mm;
	mm.modelSelection = mrpt::obs::CActionRobotMovement2D::mmThrun;
	mm.thrunModel.alfa1_rot_rot = 0.1f;
	mm.thrunModel.alfa2_rot_trans = 0;
	mm.thrunModel.alfa3_trans_trans = 0;
	mm.thrunModel.alfa4_trans_rot = 0;
	mm.thrunModel.additional_std_XY = 0;
	mm.thrunModel.additional_std_phi = 0;
	mrpt::obs::CActionRobotMovement2D act;
	act.computeFromOdometry(mrpt::poses::CPose2D(0, 0, 1.0), mm);
	mrpt::random::getRandomGenerator().randomize(7);
	std::vector<double> phi;
	for (int i = 0; i < 20000; ++i)
	{
		mrpt::poses::CPose2D s;
		act.drawSingleSample(s);
		phi.push_back(s.phi());
	}
	const double sd = std::sqrt(moments(phi).var);
	INFO("MRPT mmThrun rotation std for a 1 rad turn, alfa1 0.1: " << sd);
	CHECK(sd < 0.5 * std::sqrt(0.1));
	const auto amcl = spf::decomposeDiffMotion({0, 0, 1.0}, {0.1, 0, 0, 0});
	CHECK(amcl.sigmaRot2 == Approx(std::sqrt(0.1)));
}

TEST_CASE("AMCL likelihood field: distances and scan likelihood as nav2_amcl computes them", "[baseline][amcl]")
{
	// 4 x 3 m grid of 0.1 m cells, free everywhere except a few occupied cells.
	mrpt::maps::COccupancyGridMap2D grid(0.0f, 4.0f, 0.0f, 3.0f, 0.1f);
	grid.fill(0.9f);  // MRPT: probability of being free
	const std::vector<std::pair<int, int>> occupied{{10, 10}, {11, 10}, {30, 5}, {25, 25}};
	for (auto [cx, cy] : occupied) grid.setCell(cx, cy, 0.05f);
	grid.setCell(0, 0, 0.5f);  // unknown
	spf::LikelihoodFieldParams p;
	p.maxDist = 1.0;
	const spf::AmclLikelihoodField f(grid, p);
	CHECK(f.cell(10, 10) == spf::AmclLikelihoodField::Cell::Occupied);
	CHECK(f.cell(0, 0) == spf::AmclLikelihoodField::Cell::Unknown);
	CHECK(f.cell(5, 5) == spf::AmclLikelihoodField::Cell::Free);
	CHECK(f.freeCells().size() == std::size_t(grid.getSizeX() * grid.getSizeY()) - occupied.size() - 1);

	// Brute force: distance between cell centres to the nearest occupied cell, capped.
	std::mt19937_64 rng(3);
	std::uniform_real_distribution<double> ux(-0.5, 4.5), uy(-0.5, 3.5);
	for (int i = 0; i < 2000; ++i)
	{
		const double x = ux(rng), y = uy(rng);
		const int cx = static_cast<int>(std::floor(x / 0.1)), cy = static_cast<int>(std::floor(y / 0.1));
		double best = p.maxDist;
		if (cx >= 0 && cy >= 0 && cx < 40 && cy < 30)
			for (auto [ox, oy] : occupied) best = std::min(best, 0.1 * std::hypot(cx - ox, cy - oy));
		INFO(x << ", " << y);
		CHECK(f.distance(x, y) == Approx(best).margin(1e-6));
	}

	// A scan of 5 beams, one hitting the occupied cell (1.05, 1.05) from (0.55, 1.05) straight
	// ahead, the others invalid / beyond range / too short; max_beams 60 keeps all 5.
	mrpt::obs::CObservation2DRangeScan scan;
	scan.resizeScan(5);
	scan.aperture = static_cast<float>(M_PI / 2);
	scan.rightToLeft = true;
	scan.maxRange = 10.0f;
	const float ranges[5] = {1.0f, 2.0f, 0.5f, 12.0f, 0.0f};
	for (int i = 0; i < 5; ++i)
	{
		scan.setScanRange(i, ranges[i]);
		scan.setScanRangeValidity(i, i != 1);
	}
	spf::LikelihoodFieldBeams beams;
	f.selectBeams(scan, beams);
	// beam 1 invalid, beam 3 beyond maxRange, beam 4 at range 0 (<= min range: max range): skipped
	REQUIRE(beams.range.size() == 2);
	// Beams at -45 deg (range 1) and 0 deg (range 0.5, onto the occupied cell's centre).
	const mrpt::math::TPose2D pose(0.55, 1.05, 0.0);
	auto pz = [&](double x, double y) {
		const double z = f.distance(x, y);
		return p.zHit * std::exp(-z * z / (2 * p.sigmaHit * p.sigmaHit)) + p.zRand / 10.0;
	};
	const double e0 = pz(0.55 + std::cos(M_PI / 4), 1.05 - std::sin(M_PI / 4)), e2 = pz(1.05, 1.05);
	CHECK(f.distance(1.05, 1.05) == 0.0);
	CHECK(f.scanLikelihood(beams, pose) == Approx(1.0 + e0 * e0 * e0 + e2 * e2 * e2));

	// nav2's decimation: step (n - 1) / (max_beams - 1) over a 1083-beam scan -> 61 beams.
	mrpt::obs::CObservation2DRangeScan big;
	big.resizeScan(1083);
	big.maxRange = 50.0f;
	for (int i = 0; i < 1083; ++i)
	{
		big.setScanRange(i, 3.0f);
		big.setScanRangeValidity(i, true);
	}
	f.selectBeams(big, beams);
	CHECK(beams.range.size() == 61);
}

TEST_CASE("AMCL KLD bound: amcl's pf_resample_limit", "[baseline][amcl]")
{
	spf::AmclOptions o;
	o.minParticles = 1;
	o.maxParticles = 100000;
	o.pfErr = 0.05;
	o.pfZ = 0.99;
	CHECK(spf::kldSampleLimit(1, o) == o.maxParticles);
	// k = 101 bins: b = 2 / 900, x = 1 - b + sqrt(b) 0.99 = 1.0444468, n = ceil(100 / 0.1 x^3)
	CHECK(spf::kldSampleLimit(101, o) == 1140);
	o.minParticles = 500;
	o.maxParticles = 2000;
	CHECK(spf::kldSampleLimit(5, o) == 500);
	CHECK(spf::kldSampleLimit(1000, o) == 2000);
}
