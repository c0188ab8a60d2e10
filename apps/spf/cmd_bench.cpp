// spf bench raycast: speed of the ray casting (single rays, and scans cast as one batch as
// the likelihood does) and of one likelihood update, on a small (Riseholme) and a large
// synthetic vineyard. Single thread; see docs/likelihood.md.

#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "libspf/core/Error.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "libspf/map/SyntheticVineyard.h"

namespace
{
using spf::CSemanticWallMap;
using spf::MapGeometry;

struct BenchOptions
{
	std::string mapFile, surveyFile;
	std::size_t rays = 2'000'000;
	int repeats = 5;
	int particles = 500;
	int beams = 1083;
	double maxRange = 5.0;
	std::uint64_t seed = 1;
};

struct Rays
{
	std::vector<double> ox, oy, angle, cosA, sinA;
};

// Ray origins in the corridors: beside a random wall, 0.25-1.25 m off it to either side
// (corridors are about 2.5 m wide), any direction. With the generator seeded, the rays are
// the same on every run.
Rays corridorRays(const MapGeometry& g, std::size_t n, std::uint64_t seed)
{
	if (g.walls.empty()) throw spf::Error("bench: the map has no walls");
	std::mt19937_64 rng(seed);
	std::uniform_int_distribution<std::size_t> pick(0, g.walls.size() - 1);
	std::uniform_real_distribution<double> u01(0.0, 1.0), off(0.25, 1.25), ang(-M_PI, M_PI);
	Rays r;
	r.ox.resize(n);
	r.oy.resize(n);
	r.angle.resize(n);
	r.cosA.resize(n);
	r.sinA.resize(n);
	for (std::size_t i = 0; i < n; ++i)
	{
		const spf::Wall& w = g.walls[pick(rng)];
		const double ex = w.x1 - w.x0, ey = w.y1 - w.y0, len = std::hypot(ex, ey);
		const double s = u01(rng), d = (rng() & 1 ? 1.0 : -1.0) * off(rng);
		const double nx = len > 0 ? -ey / len : 0.0, ny = len > 0 ? ex / len : 0.0;
		r.ox[i] = w.x0 + s * ex + d * nx;
		r.oy[i] = w.y0 + s * ey + d * ny;
		r.angle[i] = ang(rng);
		r.cosA[i] = std::cos(r.angle[i]);
		r.sinA[i] = std::sin(r.angle[i]);
	}
	return r;
}

// Timings use the CPU time of this thread: on a shared machine, wall time would measure
// the other processes too. (Cache contention from them still counts against us.)
double threadSeconds()
{
	timespec ts{};
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct RayResult
{
	double castsPerSecond = 0;	//!< cast(angle), best of the repeats
	double directionCastsPerSecond = 0;	 //!< castDirection(cos, sin), best of the repeats
	double fanCastsPerSecond = 0;  //!< castFan, scans of o.beams rays, best of the repeats
	double hitFraction = 0;
	std::size_t checked = 0, mismatches = 0;
	std::size_t fanChecked = 0, fanMismatches = 0;
};

bool sameHit(const spf::RayHit& a, const spf::RayHit& b)
{
	return a.hit == b.hit && a.wall == b.wall && a.cls == b.cls && std::abs(a.range - b.range) <= 1e-9;
}

// Scans as the likelihood casts them (castFan): o.beams rays over 360 degrees from each of
// the corridor origins of `rays`, rotated by the ray's angle; as many rays in all as the
// single-ray timing. Checks the first scans against brute force.
void benchFans(const spf::WallIndex& index, const MapGeometry& g, const Rays& rays, const BenchOptions& o,
			   RayResult& res)
{
	const std::size_t beams = std::size_t(o.beams);
	const std::size_t scans = std::max<std::size_t>(1, o.rays / beams);
	std::vector<double> cb(beams), sb(beams), dx(beams), dy(beams);
	for (std::size_t i = 0; i < beams; ++i)
	{
		const double b = -M_PI + 2 * M_PI * double(i) / double(beams);
		cb[i] = std::cos(b);
		sb[i] = std::sin(b);
	}
	std::vector<spf::RayHit> hits(beams);
	spf::WallIndex::FanScratch scratch;
	auto castScan = [&](std::size_t s) {
		const std::size_t r = s % rays.ox.size();
		const double c = rays.cosA[r], sn = rays.sinA[r];
		for (std::size_t i = 0; i < beams; ++i)
		{
			dx[i] = c * cb[i] - sn * sb[i];
			dy[i] = sn * cb[i] + c * sb[i];
		}
		index.castFan(rays.ox[r], rays.oy[r], dx.data(), dy.data(), beams, o.maxRange, hits.data(), scratch);
	};
	// Exactness on a sample: brute force takes an angle, so these scans use the directions
	// (cos, sin) of the beams' angles, exactly as brute force computes them.
	// (About 3e7 wall tests in all, as brute force is slow on large maps.)
	const std::size_t checkedScans = std::min<std::size_t>(
		{scans, 200, std::max<std::size_t>(2, 30'000'000 / (beams * g.walls.size()))});
	std::vector<double> angle(beams);
	for (std::size_t s = 0; s < checkedScans; ++s)
	{
		const std::size_t r = s % rays.ox.size();
		for (std::size_t i = 0; i < beams; ++i)
		{
			angle[i] = rays.angle[r] + -M_PI + 2 * M_PI * double(i) / double(beams);
			dx[i] = std::cos(angle[i]);
			dy[i] = std::sin(angle[i]);
		}
		index.castFan(rays.ox[r], rays.oy[r], dx.data(), dy.data(), beams, o.maxRange, hits.data(), scratch);
		for (std::size_t i = 0; i < beams; ++i)
		{
			++res.fanChecked;
			const auto b = spf::castRayBruteForce(g.walls, rays.ox[r], rays.oy[r], angle[i], o.maxRange);
			if (!sameHit(hits[i], b)) ++res.fanMismatches;
		}
	}
	double best = 1e300, sink = 0;
	for (int rep = 0; rep < o.repeats; ++rep)
	{
		const double t0 = threadSeconds();
		for (std::size_t s = 0; s < scans; ++s)
		{
			castScan(s);
			sink += hits[beams / 2].range;
		}
		best = std::min(best, threadSeconds() - t0);
	}
	if (sink < 0) std::fprintf(stderr, "impossible\n");
	res.fanCastsPerSecond = double(scans * beams) / best;
}

RayResult benchRays(const spf::WallIndex& index, const MapGeometry& g, const BenchOptions& o)
{
	const Rays rays = corridorRays(g, o.rays, o.seed);
	RayResult res;
	// Exactness on a sample, as a sanity check of what is being timed.
	// (Brute force is slow on large maps: about 2e8 wall tests in all.)
	res.checked = std::min<std::size_t>(o.rays, std::max<std::size_t>(1000, 200'000'000 / g.walls.size()));
	for (std::size_t i = 0; i < res.checked; ++i)
	{
		const auto a = index.cast(rays.ox[i], rays.oy[i], rays.angle[i], o.maxRange);
		const auto b = spf::castRayBruteForce(g.walls, rays.ox[i], rays.oy[i], rays.angle[i], o.maxRange);
		if (!sameHit(a, b)) ++res.mismatches;
	}
	double best = 1e300, bestDir = 1e300;
	std::size_t hits = 0;
	for (int rep = 0; rep < o.repeats; ++rep)
	{
		hits = 0;
		double sink = 0;
		const double t0 = threadSeconds();
		for (std::size_t i = 0; i < rays.ox.size(); ++i)
		{
			const auto h = index.cast(rays.ox[i], rays.oy[i], rays.angle[i], o.maxRange);
			hits += h.hit;
			sink += h.range;
		}
		const double t1 = threadSeconds();
		for (std::size_t i = 0; i < rays.ox.size(); ++i)
			sink += index.castDirection(rays.ox[i], rays.oy[i], rays.cosA[i], rays.sinA[i], o.maxRange).range;
		const double t2 = threadSeconds();
		if (sink < 0) std::fprintf(stderr, "impossible\n");	 // keeps the loops from being elided
		best = std::min(best, t1 - t0);
		bestDir = std::min(bestDir, t2 - t1);
	}
	benchFans(index, g, rays, o, res);
	res.directionCastsPerSecond = double(rays.ox.size()) / bestDir;
	res.castsPerSecond = double(rays.ox.size()) / best;
	res.hitFraction = double(hits) / double(rays.ox.size());
	return res;
}

// A scan as the robot would see it from `truth`: `beams` bearings over 360 degrees, each
// with the range and class of the map's first hit (background at 0.95 max range if none).
spf::CObservationSemanticScan syntheticScan(
	const CSemanticWallMap& map, const mrpt::poses::CPose2D& truth, const BenchOptions& o)
{
	spf::CObservationSemanticScan s;
	s.timestamp = mrpt::Clock::fromDouble(1.0e9);
	s.maxRange = float(o.maxRange);
	for (int i = 0; i < o.beams; ++i)
	{
		const double bearing = -M_PI + 2 * M_PI * i / o.beams;
		const auto h = map.index().cast(truth.x(), truth.y(), truth.phi() + bearing, o.maxRange);
		s.beams.push_back({float(h.hit ? h.range : 0.95 * o.maxRange), float(bearing),
						   h.hit ? h.cls : spf::LandmarkClass::Background});
	}
	s.hasGps = true;
	s.gps = map.geometry().origin.toGeodetic({truth.x() + 1.0, truth.y() - 0.5, 0.0});
	s.gpsSigma = 1.5;
	return s;
}

struct UpdateResult
{
	double seconds = 0;	 //!< best of the repeats, one update of all particles
	double raysPerSecond = 0;
};

UpdateResult benchUpdate(const CSemanticWallMap& map, const BenchOptions& o)
{
	// The robot in a corridor near the middle of the map, particles spread around it.
	const Rays at = corridorRays(map.geometry(), 1, o.seed + 7);
	const mrpt::poses::CPose2D truth(at.ox[0], at.oy[0], at.angle[0]);
	const auto scan = syntheticScan(map, truth, o);
	std::mt19937_64 rng(o.seed + 11);
	std::normal_distribution<double> dxy(0.0, 0.5), dphi(0.0, 0.2);
	std::vector<mrpt::poses::CPose3D> particles;
	for (int i = 0; i < o.particles; ++i)
		particles.emplace_back(
			truth.x() + dxy(rng), truth.y() + dxy(rng), 0.0, truth.phi() + dphi(rng), 0.0, 0.0);
	double best = 1e300, sink = 0;
	for (int rep = 0; rep < o.repeats; ++rep)
	{
		const double t0 = threadSeconds();
		for (const auto& p : particles) sink += map.computeObservationLikelihood(scan, p);
		best = std::min(best, threadSeconds() - t0);
	}
	if (!std::isfinite(sink)) throw spf::Error("bench: non-finite likelihood");
	UpdateResult r;
	r.seconds = best;
	r.raysPerSecond = double(o.particles) * double(scan.beams.size()) / best;
	return r;
}

struct MapCase
{
	std::string name;
	CSemanticWallMap::Ptr map;
};

void printCase(const MapCase& c, const RayResult& r, const UpdateResult& u, const BenchOptions& o)
{
	const auto& idx = c.map->index();
	std::printf("%s\n", c.name.c_str());
	std::printf("  walls %zu, grid %d x %d cells of %.2f m, %zu wall/cell entries\n",
				idx.wallCount(), idx.cellsX(), idx.cellsY(), idx.cellSize(), idx.entryCount());
	std::printf("  random rays (%zu, %.0f%% hits within %.1f m), one core:\n", o.rays, 100 * r.hitFraction,
				o.maxRange);
	std::printf("    cast(angle):             %6.2f M rays/s (%.1f ns per ray, sin/cos included)\n",
				r.castsPerSecond / 1e6, 1e9 / r.castsPerSecond);
	std::printf("    castDirection(cos, sin): %6.2f M rays/s (%.1f ns per ray)\n",
				r.directionCastsPerSecond / 1e6, 1e9 / r.directionCastsPerSecond);
	std::printf("  scans of %d rays from one origin (corridor origins as above, rotated), one core:\n", o.beams);
	std::printf("    castFan (what the likelihood calls): %6.2f M rays/s (%.1f ns per ray)\n",
				r.fanCastsPerSecond / 1e6, 1e9 / r.fanCastsPerSecond);
	std::printf("  exactness check vs brute force: %zu single rays, %zu mismatches; %zu scan rays, %zu mismatches\n",
				r.checked, r.mismatches, r.fanChecked, r.fanMismatches);
	std::printf("  likelihood update, %d particles x %d beams: %.2f ms (%.2f M rays/s, likelihood included)\n",
				o.particles, o.beams, 1e3 * u.seconds, u.raysPerSecond / 1e6);
}

void runRaycastBench(const BenchOptions& o)
{
	std::vector<MapCase> cases;
	if (!o.mapFile.empty())
		cases.push_back({"map " + o.mapFile, CSemanticWallMap::loadFromFile(o.mapFile)});
	else if (!o.surveyFile.empty())
		cases.push_back({"survey " + o.surveyFile,
						 CSemanticWallMap::Create(spf::buildMapFromSurvey(o.surveyFile, spf::SurveyConfig{}))});
	else
		cases.push_back({"synthetic Riseholme-like vineyard (10 rows x 17 m, 2.5 m apart)",
						 CSemanticWallMap::Create(spf::makeSyntheticVineyard(spf::riseholmeLikeSpec()))});
	spf::SyntheticVineyardSpec large;
	large.rows = 200;
	large.rowLength = 150.0;
	large.bays = 26;
	large.trunksPerBay = 4;
	cases.push_back({"synthetic large vineyard (200 rows x 150 m, 2.5 m apart)",
					 CSemanticWallMap::Create(spf::makeSyntheticVineyard(large))});

	std::vector<double> nsPerRay, nsPerRayDir, nsPerRayFan;
	for (const MapCase& c : cases)
	{
		std::fprintf(stderr, "bench: %s ...\n", c.name.c_str());
		const RayResult r = benchRays(c.map->index(), c.map->geometry(), o);
		const UpdateResult u = benchUpdate(*c.map, o);
		printCase(c, r, u, o);
		if (r.mismatches || r.fanMismatches) throw spf::Error("bench: ray casting disagrees with brute force");
		nsPerRay.push_back(1e9 / r.castsPerSecond);
		nsPerRayDir.push_back(1e9 / r.directionCastsPerSecond);
		nsPerRayFan.push_back(1e9 / r.fanCastsPerSecond);
	}
	std::printf("per-ray time, large / small: %.2f with cast(angle), %.2f with castDirection, %.2f with castFan\n",
				nsPerRay[1] / nsPerRay[0], nsPerRayDir[1] / nsPerRayDir[0], nsPerRayFan[1] / nsPerRayFan[0]);
	std::printf("(CPU time of this thread; the best of %d runs)\n", o.repeats);
}

void setupBenchCommands(CLI::App& app)
{
	auto* bench = spf::cli::benchGroup(app);
	auto opts = std::make_shared<BenchOptions>();
	auto* ray = bench->add_subcommand(
		"raycast", "Ray casts per second and one likelihood update, small and large vineyard");
	ray->add_option("--map", opts->mapFile, "Small map: a map file (spf map build)")->check(CLI::ExistingFile);
	ray->add_option("--survey", opts->surveyFile, "Small map: built from this survey (default configuration)")
		->check(CLI::ExistingFile);
	ray->add_option("--rays", opts->rays, "Rays per timing run")->capture_default_str();
	ray->add_option("--repeats", opts->repeats, "Timing runs (the best is reported)")->capture_default_str();
	ray->add_option("--particles", opts->particles, "Particles of the likelihood update")->capture_default_str();
	ray->add_option("--beams", opts->beams, "Rays per scan (castFan) and beams of the likelihood update")->capture_default_str();
	ray->add_option("--seed", opts->seed, "Seed of the rays and particles")->capture_default_str();
	ray->callback([opts] {
		if (!opts->mapFile.empty() && !opts->surveyFile.empty())
			throw spf::Error("bench raycast: give --map or --survey, not both");
		if (opts->rays < 1 || opts->repeats < 1 || opts->particles < 1 || opts->beams < 1)
			throw spf::Error("bench raycast: counts must be positive");
		runRaycastBench(*opts);
	});
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBenchCommands)
