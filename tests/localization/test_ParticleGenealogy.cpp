// The smoother's ancestry against a brute-force reference: every final particle's path traced
// link by link with the shifts added up, every step's weighted moments summed directly. Long
// enough that extinct lineages are dropped on the way, so the pruning is checked too.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "libspf/localization/ParticleGenealogy.h"

namespace
{
using spf::kNoLineage;
using spf::ParticleGenealogy;
using spf::PoseGaussian;
using spf::VineyardParticle;

/** What the reference keeps of every recorded node: pose, parent (in its own numbering) and
 * the shift that came with it. */
struct RefNode
{
	float x, y, phi;
	std::size_t parent;
	float shiftX, shiftY;
};
constexpr std::size_t kRoot = static_cast<std::size_t>(-1);

struct Recording
{
	std::vector<std::vector<RefNode>> steps;  //!< per step, per particle at that step
	std::vector<double> times;
	std::vector<std::size_t> finalNodes;  //!< each final particle's node in the last step
	std::vector<VineyardParticle> finalParticles;
	std::vector<double> finalLogWeights;
};

/** Records the particles as the next step, in the genealogy and in the reference. */
void recordBoth(ParticleGenealogy& genealogy, Recording& r, double t, std::vector<VineyardParticle>& ps,
	const std::vector<std::size_t>& refNode)
{
	std::vector<RefNode> nodes;
	for (std::size_t i = 0; i < ps.size(); ++i)
		nodes.push_back({float(ps[i].x), float(ps[i].y), float(ps[i].phi), refNode[i], float(ps[i].pastShiftX),
			float(ps[i].pastShiftY)});
	genealogy.record(t, ps);
	r.steps.push_back(nodes);
	r.times.push_back(t);
}

/** A random recording: random walks, resampling by index, copies with shifts now and then. */
Recording simulate(ParticleGenealogy& genealogy, std::size_t particles, std::size_t steps, unsigned seed)
{
	std::mt19937 rng(seed);
	std::normal_distribution<double> step(0.0, 0.05);
	std::uniform_int_distribution<std::size_t> pick(0, particles - 1);
	std::uniform_real_distribution<double> u(0, 1);
	Recording r;
	std::vector<VineyardParticle> ps(particles);
	std::vector<std::size_t> refNode(particles, kRoot);	 // each particle's node in the reference's last step
	for (auto& p : ps) p.x = 10 + u(rng), p.y = -5 + u(rng), p.phi = 3.0 * (u(rng) - 0.5);
	double t = 100;
	for (std::size_t k = 0; k < steps; ++k)
	{
		t += 0.2 + 0.3 * u(rng);
		recordBoth(genealogy, r, t, ps, refNode);
		for (std::size_t i = 0; i < particles; ++i) refNode[i] = i;
		// Resampling by index: each particle becomes a copy of a random one (with its past).
		if (u(rng) < 0.5)
		{
			const auto before = ps;
			const auto nodesBefore = refNode;
			for (std::size_t i = 0; i < particles; ++i)
			{
				const std::size_t src = pick(rng) % (particles / 2 + 1);  // favour the first half: lineages die
				ps[i] = before[src];
				refNode[i] = nodesBefore[src];
			}
		}
		// Hypothesis copies: a shift now and then, its claim about the past carried along.
		for (auto& p : ps)
			if (u(rng) < 0.1)
			{
				const double sx = u(rng) < 0.5 ? 2.7 : 0.0, sy = sx == 0 ? 1.3 : 0.0;
				p.x += sx, p.y += sy;
				p.pastShiftX += sx, p.pastShiftY += sy;
			}
		for (auto& p : ps) p.x += step(rng), p.y += step(rng), p.phi = std::remainder(p.phi + step(rng), 2 * M_PI);
	}
	// One more record so that the final particles' pending shifts are in a node, then weights.
	recordBoth(genealogy, r, t + 0.25, ps, refNode);
	for (std::size_t i = 0; i < particles; ++i)
	{
		r.finalNodes.push_back(i);
		r.finalLogWeights.push_back(-3.0 * u(rng));
	}
	r.finalParticles = ps;
	return r;
}

/** The reference: every final particle's path walked back, adding up the shifts on the way. */
std::vector<PoseGaussian> bruteForce(const Recording& r)
{
	const std::size_t steps = r.steps.size();
	struct Sample
	{
		double w, x, y, phi;
	};
	std::vector<std::vector<Sample>> samples(steps);
	for (std::size_t i = 0; i < r.finalNodes.size(); ++i)
	{
		const double w = std::exp(r.finalLogWeights[i]);
		std::size_t node = r.finalNodes[i];
		double ox = 0, oy = 0;
		for (std::size_t k = steps; k-- > 0;)
		{
			const RefNode& n = r.steps[k][node];
			samples[k].push_back({w, n.x + ox, n.y + oy, n.phi});
			if (n.parent == kRoot) break;
			ox += n.shiftX;
			oy += n.shiftY;
			node = n.parent;
		}
	}
	std::vector<PoseGaussian> out(steps);
	for (std::size_t k = 0; k < steps; ++k)
	{
		double W = 0, mx = 0, my = 0, s = 0, c = 0;
		for (const auto& e : samples[k]) W += e.w, mx += e.w * e.x, my += e.w * e.y, s += e.w * std::sin(e.phi), c += e.w * std::cos(e.phi);
		mx /= W, my /= W;
		const double mphi = std::atan2(s, c);
		out[k].t = r.times[k];
		out[k].pose = {mx, my, mphi};
		out[k].cov.setZero();
		for (const auto& e : samples[k])
		{
			const double d[3] = {e.x - mx, e.y - my, std::remainder(e.phi - mphi, 2 * M_PI)};
			for (int a = 0; a < 3; ++a)
				for (int b = 0; b < 3; ++b) out[k].cov(a, b) += e.w / W * d[a] * d[b];
		}
	}
	return out;
}
}  // namespace

TEST_CASE("Particle genealogy: smoothed moments equal a brute-force walk of every final path", "[localization]")
{
	for (unsigned seed : {1u, 2u, 3u})
	{
		ParticleGenealogy genealogy;
		const auto r = simulate(genealogy, 20, 400, seed);
		// The ancestry was pruned on the way (4 020 nodes recorded, most of them extinct).
		CHECK(genealogy.nodes() < 20 * 401 / 2);
		const auto smoothed = genealogy.smooth(r.finalParticles, r.finalLogWeights);
		const auto reference = bruteForce(r);
		REQUIRE(smoothed.size() == reference.size());
		double worstMean = 0, worstCov = 0;
		for (std::size_t k = 0; k < smoothed.size(); ++k)
		{
			CHECK(smoothed[k].t == reference[k].t);
			worstMean = std::max({worstMean, std::abs(smoothed[k].pose.x - reference[k].pose.x),
				std::abs(smoothed[k].pose.y - reference[k].pose.y),
				std::abs(std::remainder(smoothed[k].pose.phi - reference[k].pose.phi, 2 * M_PI))});
			for (int a = 0; a < 3; ++a)
				for (int b = 0; b < 3; ++b) worstCov = std::max(worstCov, std::abs(smoothed[k].cov(a, b) - reference[k].cov(a, b)));
		}
		INFO("seed " << seed << ": worst mean difference " << worstMean << ", covariance " << worstCov);
		CHECK(worstMean < 1e-9);
		CHECK(worstCov < 1e-7);
	}
}

TEST_CASE("Particle genealogy: a mode that dies later drops out of every earlier step", "[localization]")
{
	// Two clusters 1.3 m apart along y for 50 steps; then the second one's weight goes to zero.
	ParticleGenealogy genealogy;
	std::vector<VineyardParticle> ps(10);
	for (std::size_t i = 0; i < ps.size(); ++i) ps[i].y = i < 5 ? 0.0 : 1.3;
	for (int k = 0; k < 50; ++k)
	{
		genealogy.record(k * 0.3, ps);
		for (auto& p : ps) p.x += 0.1;
	}
	std::vector<double> logW(ps.size(), 0.0);
	const auto both = genealogy.smooth(ps, logW);
	for (std::size_t i = 5; i < ps.size(); ++i) logW[i] = -1e4;
	const auto survivor = genealogy.smooth(ps, logW);
	REQUIRE(survivor.size() == 50);
	CHECK(both[10].pose.y == Approx(0.65));
	for (const auto& g : survivor)
	{
		CHECK(g.pose.y == Approx(0.0).margin(1e-12));
		CHECK(g.cov(1, 1) == Approx(0.0).margin(1e-12));
	}
}

TEST_CASE("Particle genealogy: a copy's shift moves its whole recorded past, a later copy's adds to it", "[localization]")
{
	// One particle standing still; after step 9 a copy one vine along (1.3 m) replaces it,
	// after step 10 a copy of that one vine back.
	ParticleGenealogy genealogy;
	std::vector<VineyardParticle> ps(1);
	for (int k = 0; k < 10; ++k) genealogy.record(k * 1.0, ps);
	ps[0].y += 1.3;
	ps[0].pastShiftY += 1.3;
	genealogy.record(10.0, ps);
	const auto once = genealogy.smooth(ps, {0.0});
	REQUIRE(once.size() == 11);
	for (const auto& g : once) CHECK(g.pose.y == Approx(1.3));
	ps[0].y -= 1.3;
	ps[0].pastShiftY -= 1.3;
	genealogy.record(11.0, ps);
	const auto back = genealogy.smooth(ps, {0.0});
	REQUIRE(back.size() == 12);
	for (const auto& g : back) CHECK(g.pose.y == Approx(0.0).margin(1e-12));
}

TEST_CASE("Particle genealogy: a whole-set move shifts the steps since its changepoint", "[localization]")
{
	ParticleGenealogy genealogy;
	std::vector<VineyardParticle> ps(4);
	for (int k = 0; k < 10; ++k) genealogy.record(k * 1.0, ps);
	genealogy.shiftPastSince(4.5, {2.7, 0});  // off since 4.5 s, moved after the step at 9 s
	for (auto& p : ps) p.x += 2.7;
	genealogy.record(10.0, ps);
	const auto g = genealogy.smooth(ps, std::vector<double>(ps.size(), 0.0));
	REQUIRE(g.size() == 11);
	for (int k = 0; k <= 4; ++k) CHECK(g[k].pose.x == Approx(0.0).margin(1e-12));
	for (int k = 5; k <= 10; ++k) CHECK(g[k].pose.x == Approx(2.7));
}

namespace
{
/** Steps 0-4 s: three particles on the track (x = 0), one a row short of it (x = -2.7); at 5 s
 * the minority wins, the set is all copies of it and its estimate a row off, to 9 s. */
std::vector<VineyardParticle> recordMinorityThatWins(ParticleGenealogy& genealogy)
{
	std::vector<VineyardParticle> ps(4);
	ps[3].x = -2.7;
	for (int k = 0; k < 5; ++k) genealogy.record(k * 1.0, ps, mrpt::math::TPoint2D(0, 0));
	for (auto& p : ps) p = ps[3];
	for (int k = 5; k < 10; ++k) genealogy.record(k * 1.0, ps, mrpt::math::TPoint2D(-2.7, 0));
	return ps;
}
}  // namespace

TEST_CASE("Particle genealogy: before a move's changepoint, ancestors one row short of the track are moved onto it", "[localization]")
{
	ParticleGenealogy genealogy;
	auto ps = recordMinorityThatWins(genealogy);
	// The GPS moves the set back a row: off since 4.5 s.
	genealogy.shiftPastSince(4.5, {2.7, 0});
	for (auto& p : ps) p.x += 2.7;
	genealogy.record(10.0, ps, mrpt::math::TPoint2D(0, 0));
	const auto g = genealogy.smooth(ps, std::vector<double>(ps.size(), 0.0));
	REQUIRE(g.size() == 11);
	// The surviving lineage was the minority all along; on the track before the changepoint too.
	for (int k = 0; k <= 10; ++k) CHECK(g[k].pose.x == Approx(0.0).margin(1e-6));
}

TEST_CASE("Particle genealogy: ancestors a row short of the track inside a turned window are moved the turned way", "[localization]")
{
	ParticleGenealogy genealogy;
	// As above, but the whole record is then turned round through the origin: in the turned
	// frame the minority was a row on the other side (+2.7), and the move back is -2.7.
	auto ps = recordMinorityThatWins(genealogy);
	genealogy.reflectPastSince(0.0, {0, 0});
	for (auto& p : ps) p.x = -p.x, p.y = -p.y, p.phi += M_PI;
	genealogy.record(10.0, ps, mrpt::math::TPoint2D(2.7, 0));
	genealogy.shiftPastSince(4.5, {-2.7, 0});
	for (auto& p : ps) p.x -= 2.7;
	genealogy.record(11.0, ps, mrpt::math::TPoint2D(0, 0));
	const auto g = genealogy.smooth(ps, std::vector<double>(ps.size(), 0.0));
	REQUIRE(g.size() == 12);
	for (int k = 0; k <= 11; ++k) CHECK(g[k].pose.x == Approx(0.0).margin(1e-6));
}

TEST_CASE("Particle genealogy: refuses weights that do not match the particles", "[localization]")
{
	ParticleGenealogy genealogy;
	std::vector<VineyardParticle> ps(3);
	genealogy.record(0.0, ps);
	CHECK_THROWS_WITH(genealogy.smooth(ps, {0.0}), Catch::Contains("differ in number"));
	std::vector<VineyardParticle> stranger(1);
	CHECK_THROWS_WITH(genealogy.smooth(stranger, {0.0}), Catch::Contains("outside the recorded ancestry"));
}

TEST_CASE("Particle genealogy: a turn of the whole set reflects the steps since it, copies' shifts with them", "[localization]")
{
	ParticleGenealogy genealogy;
	std::vector<VineyardParticle> ps(2);
	ps[0].x = 1, ps[1].x = 3;  // the set at x = 2 on average, heading 0
	for (int k = 0; k < 10; ++k) genealogy.record(k * 1.0, ps);
	// Turned round through (4, 1) after the step at 9 s: driven the wrong way since 4.5 s.
	genealogy.reflectPastSince(4.5, {4, 1});
	for (auto& p : ps) p.x = 8 - p.x, p.y = 2 - p.y, p.phi = M_PI;
	genealogy.record(10.0, ps);
	// Then a copy one vine along: particle 1 replaced by particle 0 moved by +1.1 in y, claiming
	// its source's past was 1.1 m on in the turned frame.
	ps[1] = ps[0];
	ps[1].y += 1.1;
	ps[1].pastShiftY = 1.1;
	genealogy.record(11.0, ps);
	// Only the copy's lineage survives.
	const auto g = genealogy.smooth(ps, {-1e9, 0.0});
	REQUIRE(g.size() == 12);
	// Before the turn's window: the untouched frame, shifted by the copy's claim as is.
	for (int k = 0; k <= 4; ++k)
	{
		CHECK(g[k].pose.x == Approx(1.0));
		CHECK(g[k].pose.y == Approx(1.1));
		CHECK(g[k].pose.phi == Approx(0.0).margin(1e-6));
	}
	// In it: reflected through (4, 1), the claim in the turned frame.
	for (int k = 5; k <= 9; ++k)
	{
		CHECK(g[k].pose.x == Approx(7.0));
		CHECK(g[k].pose.y == Approx(2.0 + 1.1));
		CHECK(std::abs(g[k].pose.phi) == Approx(M_PI).margin(1e-6));
	}
	CHECK(g[10].pose.x == Approx(7.0));
	CHECK(g[10].pose.y == Approx(2.0 + 1.1));
	CHECK(g[11].pose.y == Approx(2.0 + 1.1));
}
