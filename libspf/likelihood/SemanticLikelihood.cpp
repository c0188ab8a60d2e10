#include "libspf/likelihood/SemanticLikelihood.h"

#include "libspf/geometry/LandmarkIndex.h"

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"

namespace spf
{
void TSemanticLikelihoodOptions::validate() const
{
	const OptionCheck require("semantic likelihood options");
	const NumericRange positive = NumericRange::above(0), nonNegative = NumericRange::atLeast(0);
	require(sigma_obs, positive, "sigma_obs must be > 0");
	require(lambda_h, nonNegative, "lambda_h must be >= 0");
	require(lambda_m, nonNegative, "lambda_m must be >= 0");
	require(max_range, positive, "max_range must be > 0");
	require(landmark_weight, nonNegative, "landmark_weight must be >= 0");
	require(landmark_sigma, positive, "landmark_sigma must be > 0");
	require(landmark_gate, positive, "landmark_gate must be > 0");
	require(range_error_cap, nonNegative, "range_error_cap must be >= 0");
	require(weight_pole, nonNegative, "weight_pole must be >= 0");
	require(weight_trunk, nonNegative, "weight_trunk must be >= 0");
	require(weight_background, nonNegative, "weight_background must be >= 0");
	require(!std::isnan(gps_sigma), "gps_sigma must be a number");
	require(gps_outlier_k, nonNegative, "gps_outlier_k must be >= 0");
	require(obs_scale, positive, "obs_scale must be > 0");
	require(alpha_K, positive, "alpha_K must be > 0");
	require(alpha_min >= 0 && alpha_max <= 1 && alpha_min <= alpha_max, "need 0 <= alpha_min <= alpha_max <= 1");
	require(static_alpha, NumericRange::closed(0, 1), "static_alpha must be in [0, 1]");
}

double TSemanticLikelihoodOptions::classWeight(LandmarkClass c) const
{
	switch (c)
	{
		case LandmarkClass::Pole: return weight_pole;
		case LandmarkClass::Trunk: return weight_trunk;
		case LandmarkClass::Background: return weight_background;
	}
	return 0;
}

void TSemanticLikelihoodOptions::loadFromConfigFile(
	const mrpt::config::CConfigFileBase& source, const std::string& section)
{
	sigma_obs = readNumber(source, section, "sigma_obs", sigma_obs);
	lambda_h = readNumber(source, section, "lambda_h", lambda_h);
	lambda_m = readNumber(source, section, "lambda_m", lambda_m);
	max_range = readNumber(source, section, "max_range", max_range);
	weight_pole = readNumber(source, section, "weight_pole", weight_pole);
	weight_trunk = readNumber(source, section, "weight_trunk", weight_trunk);
	weight_background = readNumber(source, section, "weight_background", weight_background);
	use_background = readBoolean(source, section, "use_background", use_background);
	use_gps = readBoolean(source, section, "use_gps", use_gps);
	gps_sigma = readNumber(source, section, "gps_sigma", gps_sigma);
	gps_outlier_k = readNumber(source, section, "gps_outlier_k", gps_outlier_k);
	obs_scale = readNumber(source, section, "obs_scale", obs_scale);
	alpha_K = readNumber(source, section, "alpha_K", alpha_K);
	alpha_min = readNumber(source, section, "alpha_min", alpha_min);
	alpha_max = readNumber(source, section, "alpha_max", alpha_max);
	adaptive_alpha = readBoolean(source, section, "adaptive_alpha", adaptive_alpha);
	alpha_per_particle = readBoolean(source, section, "alpha_per_particle", alpha_per_particle);
	range_error_cap = readNumber(source, section, "range_error_cap", range_error_cap);
	landmark_weight = readNumber(source, section, "landmark_weight", landmark_weight);
	landmark_sigma = readNumber(source, section, "landmark_sigma", landmark_sigma);
	landmark_gate = readNumber(source, section, "landmark_gate", landmark_gate);
	landmark_match_class = readBoolean(source, section, "landmark_match_class", landmark_match_class);
	static_alpha = readNumber(source, section, "static_alpha", static_alpha);
	try
	{
		validate();
	}
	catch (const Error& e)
	{
		throw Error(std::string(e.what()) + " (section [" + section + "])");
	}
}

void TSemanticLikelihoodOptions::saveToConfigFile(
	mrpt::config::CConfigFileBase& c, const std::string& s) const
{
	MRPT_SAVE_CONFIG_VAR_COMMENT(sigma_obs, "[m] std. dev. of the range error of a correct hit");
	MRPT_SAVE_CONFIG_VAR_COMMENT(lambda_h, "[m] penalty of a hit on a wall of another class");
	MRPT_SAVE_CONFIG_VAR_COMMENT(lambda_m, "[m] penalty of a miss");
	MRPT_SAVE_CONFIG_VAR_COMMENT(max_range, "[m] ray length");
	MRPT_SAVE_CONFIG_VAR_COMMENT(weight_pole, "class weight of pole beams");
	MRPT_SAVE_CONFIG_VAR_COMMENT(weight_trunk, "class weight of trunk beams");
	MRPT_SAVE_CONFIG_VAR_COMMENT(weight_background, "class weight of background beams");
	MRPT_SAVE_CONFIG_VAR_COMMENT(use_background, "use background beams (hit/miss only)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(use_gps, "fuse the GPS fix carried by the scan");
	MRPT_SAVE_CONFIG_VAR_COMMENT(gps_sigma, "[m] GPS sigma per axis; <= 0: the fix's stated sigma");
	MRPT_SAVE_CONFIG_VAR_COMMENT(obs_scale, "multiplies log p_obs: the weight of a whole scan (1: eq. 4, a scan weighs like one beam)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(gps_outlier_k, "GPS residuals beyond this many sigmas cost no more (0: plain Gaussian)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(alpha_K, "K of alpha = 1 / (1 + N_sem / K)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(alpha_min, "lower clamp of alpha");
	MRPT_SAVE_CONFIG_VAR_COMMENT(alpha_max, "upper clamp of alpha");
	MRPT_SAVE_CONFIG_VAR_COMMENT(adaptive_alpha, "alpha per particle from N_sem (else static_alpha)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(range_error_cap, "[m] largest range error a hit counts (0: unbounded)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(landmark_weight, "weight of the point-landmark term (0: off)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(landmark_sigma, "[m] std. dev. of a detected landmark's position");
	MRPT_SAVE_CONFIG_VAR_COMMENT(landmark_gate, "[m] distance at which a detection counts as unexplained");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
		landmark_match_class, "match a detection only against surveyed landmarks of its class");
	MRPT_SAVE_CONFIG_VAR_COMMENT(
		alpha_per_particle, "N_sem = the particle's correct semantic hits (else the scan's semantic beams)");
	MRPT_SAVE_CONFIG_VAR_COMMENT(static_alpha, "alpha when adaptive_alpha = false");
}

bool operator==(const TSemanticLikelihoodOptions& a, const TSemanticLikelihoodOptions& b)
{
	return a.sigma_obs == b.sigma_obs && a.lambda_h == b.lambda_h && a.lambda_m == b.lambda_m &&
		   a.max_range == b.max_range && a.weight_pole == b.weight_pole &&
		   a.weight_trunk == b.weight_trunk && a.weight_background == b.weight_background &&
		   a.use_background == b.use_background && a.use_gps == b.use_gps &&
		   a.gps_sigma == b.gps_sigma && a.gps_outlier_k == b.gps_outlier_k && a.obs_scale == b.obs_scale && a.alpha_K == b.alpha_K && a.alpha_min == b.alpha_min &&
		   a.alpha_max == b.alpha_max && a.adaptive_alpha == b.adaptive_alpha && a.alpha_per_particle == b.alpha_per_particle && a.range_error_cap == b.range_error_cap && a.landmark_weight == b.landmark_weight &&
		   a.landmark_sigma == b.landmark_sigma && a.landmark_gate == b.landmark_gate &&
		   a.landmark_match_class == b.landmark_match_class &&
		   a.static_alpha == b.static_alpha;
}

namespace
{
// The filter evaluates one scan for hundreds of particles in a row. Each thread keeps the
// cosine and sine of the last scan's bearings and the last fix in local coordinates, and
// reuses them while the *contents* match (compared, not identified by address), so the
// cache can never be stale and threads never share it.
struct ScanCache
{
	// The scan the ray table was built for (a bitwise copy of its beams, the ray length and
	// whether background beams are used), and the table: the beams that are cast, with the
	// cosine and sine of their bearings. Built once per scan; a pose only rotates it.
	std::vector<SemanticBeam> tableBeams;
	double tableRange = -1;
	bool tableUseBackground = false;
	std::vector<std::uint32_t> rayBeam;
	std::vector<double> rayCos, raySin;
	// Per call: the rays' world directions and their hits.
	std::vector<double> rayDx, rayDy;
	std::vector<RayHit> rayHit;
	WallIndex::FanScratch fan;
	bool gpsValid = false;
	GeodeticPoint gps;
	GeoOrigin origin;
	double gpsX = 0, gpsY = 0;

	// The beams within the ray length and the free-space beams (range +inf: no return within
	// max_range, cast to the ray length); other beams beyond it, or unusable, are not part of N.
	void updateRayTable(const std::vector<SemanticBeam>& beams, double range, bool useBackground)
	{
		const std::size_t n = beams.size();
		if (tableRange == range && tableUseBackground == useBackground && tableBeams.size() == n &&
			(n == 0 || std::memcmp(tableBeams.data(), beams.data(), n * sizeof(SemanticBeam)) == 0))
			return;
		tableBeams.assign(beams.begin(), beams.end());
		tableRange = range;
		tableUseBackground = useBackground;
		rayBeam.clear();
		rayCos.clear();
		raySin.clear();
		for (std::size_t i = 0; i < n; ++i)
		{
			const SemanticBeam& beam = beams[i];
			const double r = beam.range;
			const double c = std::cos(double(beam.bearing)), s = std::sin(double(beam.bearing));
			if (!(beam.isFreeSpace() || (r >= 0.0 && r <= range)) || !std::isfinite(c)) continue;
			if (beam.cls == LandmarkClass::Background && !useBackground) continue;
			rayBeam.push_back(std::uint32_t(i));
			rayCos.push_back(c);
			raySin.push_back(s);
		}
		rayDx.resize(rayBeam.size());
		rayDy.resize(rayBeam.size());
		rayHit.resize(rayBeam.size());
	}

	void updateGps(const GeodeticPoint& g, const GeoOrigin& o)
	{
		if (gpsValid && g.lat_deg == gps.lat_deg && g.lon_deg == gps.lon_deg &&
			g.height_m == gps.height_m && o == origin)
			return;
		const auto local = o.toLocal(g);
		gps = g;
		origin = o;
		gpsX = local.x;
		gpsY = local.y;
		gpsValid = true;
	}
};

// This thread's scratch, reached through a call that is not inlined: inlined, the compiler
// recomputes a thread_local's address (a __tls_get_addr call in a shared library) at every use
// inside the beam loops, about a tenth of the likelihood's time.
[[gnu::noinline]] ScanCache& threadScanCache()
{
	thread_local ScanCache cache;
	return cache;
}
}  // namespace

double gpsAlpha(const TSemanticLikelihoodOptions& opt, int nSem)
{
	return opt.adaptive_alpha ? std::clamp(1.0 / (1.0 + nSem / opt.alpha_K), opt.alpha_min, opt.alpha_max)
							  : opt.static_alpha;
}

namespace
{
// The robot pose in the map, with the cosine and sine of its heading.
struct PlanarPose
{
	double x, y, phi, c, s;
};

// The constants of eq. (3) for one call: the Gaussian's 1/(2 sigma^2), the penalties, the
// range error cap, the ray length and the class weights.
struct BeamCosts
{
	double range, inv2s2, penaltyHit, penaltyMiss, cap;
	double weight[kNumClasses];

	BeamCosts(const TSemanticLikelihoodOptions& opt, const CObservationSemanticScan& obs)
		: range(std::min(opt.max_range, double(obs.maxRange))),
		  inv2s2(1.0 / (2.0 * opt.sigma_obs * opt.sigma_obs)),
		  penaltyHit(-opt.lambda_h * opt.lambda_h * inv2s2),
		  penaltyMiss(-opt.lambda_m * opt.lambda_m * inv2s2),
		  cap(opt.range_error_cap),
		  weight{opt.weight_background, opt.weight_trunk, opt.weight_pole}
	{
	}
	double capped(double dr) const { return (cap > 0 && dr > cap) ? cap : dr; }
};

// Eq. (3) for one return against the wall its ray hit, weighted by its class; counts it in `b`.
inline double scoreReturn(const SemanticBeam& beam, const RayHit& hit, const BeamCosts& c, LikelihoodBreakdown& b)
{
	const bool background = beam.cls == LandmarkClass::Background;
	double lp;
	if (hit.hit && (background || hit.cls == beam.cls))
	{
		const double e = c.capped(std::abs(double(beam.range) - hit.range));
		lp = -e * e * c.inv2s2;
		++(background ? b.backgroundHits : b.correctHits);
	}
	else if (hit.hit)
	{
		lp = c.penaltyHit;
		++b.wrongHits;
	}
	else
	{
		lp = c.penaltyMiss;
		++(background ? b.backgroundMisses : b.misses);
	}
	++b.beamsUsed;
	return c.weight[classIndex(beam.cls)] * lp;
}

// A beam that returned nothing before the ray length but passes where this pose has a wall:
// its range error is at least the rest of the ray, so it costs what a background return that
// far behind the wall costs. Not part of N (eq. 4 averages the returns), so the balance of the
// returns is the same with or without free-space beams.
inline double scoreFreeSpace(const RayHit& hit, const BeamCosts& c, LikelihoodBreakdown& b)
{
	if (!hit.hit) return 0.0;
	const double e = c.capped(c.range - hit.range);
	++b.freeSpaceHits;
	return c.weight[classIndex(LandmarkClass::Background)] * (-e * e * c.inv2s2);
}

// Eqs. (3)-(4) before the division by N: the usable beams (their world directions already in
// the cache, collectRaysFor) cast together from the sensor pose (one origin: castFan), each scored
// against the wall it hits. Returns the sum of omega_c log p(o_i); fills the hit and miss
// counters and beamsUsed of `b`.
double beamLogSum(const WallIndex& index, const CObservationSemanticScan& obs, const PlanarPose& p,
	const BeamCosts& costs, ScanCache& cache, LikelihoodBreakdown& b)
{
	// Sensor pose in the map: robot (+) the sensor's planar offset.
	const double sx = obs.sensorPose.x(), sy = obs.sensorPose.y();
	const double ox = p.x + p.c * sx - p.s * sy, oy = p.y + p.s * sx + p.c * sy;
	const std::size_t nRays = cache.rayBeam.size();
	index.castFan(ox, oy, cache.rayDx.data(), cache.rayDy.data(), nRays, costs.range, cache.rayHit.data(), cache.fan);
	double sum = 0;
	for (std::size_t j = 0; j < nRays; ++j)
	{
		const SemanticBeam& beam = obs.beams[cache.rayBeam[j]];
		sum += beam.isFreeSpace() ? scoreFreeSpace(cache.rayHit[j], costs, b) : scoreReturn(beam, cache.rayHit[j], costs, b);
	}
	return sum;
}

// The point-landmark term: each detected centre (robot frame) taken to the map, its squared
// distance to the nearest surveyed landmark (capped by the gate). Returns log p_landmarks.
double landmarkLogLikelihood(const LandmarkIndex& landmarks, const TSemanticLikelihoodOptions& opt,
	const CObservationSemanticScan& obs, const PlanarPose& p)
{
	double lsum = 0;
	for (const SemanticLandmark& l : obs.landmarks)
	{
		const double mx = p.x + p.c * l.x - p.s * l.y, my = p.y + p.s * l.x + p.c * l.y;
		const bool byClass = opt.landmark_match_class && l.cls != LandmarkClass::Background;
		lsum += landmarks.nearestSquaredDistance(
			mx, my, opt.landmark_gate, byClass ? std::optional<LandmarkClass>(l.cls) : std::nullopt);
	}
	return -lsum / (2.0 * opt.landmark_sigma * opt.landmark_sigma * static_cast<double>(obs.landmarks.size()));
}

// Eq. (5): the fix's sigma when the scan carries a usable fix the options use, else nullopt.
std::optional<double> usableGpsSigma(const TSemanticLikelihoodOptions& opt, const CObservationSemanticScan& obs)
{
	const double sigma = opt.gps_sigma > 0 ? opt.gps_sigma : obs.gpsSigma;
	if (opt.use_gps && obs.hasGps && std::isfinite(sigma) && sigma > 0 && std::isfinite(obs.gps.lat_deg) &&
		std::isfinite(obs.gps.lon_deg) && std::isfinite(obs.gps.height_m))
		return sigma;
	return std::nullopt;
}
}  // namespace

namespace
{
// The rays' world directions for a robot heading `phi` (the scan's ray table turned by the
// sensor's heading): the same for every pose with that heading, so a batch of translated poses
// collects them once.
void collectRaysFor(const TSemanticLikelihoodOptions& opt, const CObservationSemanticScan& obs, double phi,
	const BeamCosts& costs, ScanCache& cache)
{
	cache.updateRayTable(obs.beams, costs.range, opt.use_background);
	const double yaw = phi + obs.sensorPose.yaw();
	const double cs = std::cos(yaw), ss = std::sin(yaw);
	const std::size_t n = cache.rayBeam.size();
	const double* const c = cache.rayCos.data();
	const double* const s = cache.raySin.data();
	double* const dx = cache.rayDx.data();
	double* const dy = cache.rayDy.data();
	for (std::size_t j = 0; j < n; ++j)
	{
		dx[j] = cs * c[j] - ss * s[j];
		dy[j] = ss * c[j] + cs * s[j];
	}
}

// Eq. (6) at one pose whose rays are in the cache.
double scorePose(const WallIndex& index, const TSemanticLikelihoodOptions& opt, const GeoOrigin& origin,
	const CObservationSemanticScan& obs, const PlanarPose& pose, const BeamCosts& costs, ScanCache& cache,
	const LandmarkIndex* landmarks, LikelihoodBreakdown* breakdown)
{
	LikelihoodBreakdown b;
	const double sum = beamLogSum(index, obs, pose, costs, cache, b);
	b.logPObs = b.beamsUsed > 0 ? sum / b.beamsUsed : 0.0;
	if (opt.landmark_weight > 0 && landmarks && !landmarks->empty() && !obs.landmarks.empty())
	{
		b.landmarksUsed = static_cast<int>(obs.landmarks.size());
		b.logPLandmarks = landmarkLogLikelihood(*landmarks, opt, obs, pose);
		b.logPObs += opt.landmark_weight * b.logPLandmarks;
	}
	b.logPObs *= opt.obs_scale;
	b.nSem = opt.alpha_per_particle ? b.correctHits : b.correctHits + b.wrongHits + b.misses;
	b.total = b.logPObs;

	if (const auto gpsSigma = usableGpsSigma(opt, obs))
	{
		cache.updateGps(obs.gps, origin);
		const double ex = pose.x - cache.gpsX, ey = pose.y - cache.gpsY;
		const double z2 = (ex * ex + ey * ey) / (*gpsSigma * *gpsSigma);
		const double k2 = opt.gps_outlier_k * opt.gps_outlier_k;
		b.logPGps = -0.5 * (opt.gps_outlier_k > 0 && z2 > k2 ? k2 : z2);
		b.alpha = gpsAlpha(opt, b.nSem);
		b.gpsUsed = true;
		b.total = (1.0 - b.alpha) * b.logPObs + b.alpha * b.logPGps;
	}
	if (!std::isfinite(b.total)) b.total = kUnusablePoseLogLikelihood;
	if (breakdown) *breakdown = b;
	return b.total;
}

bool finitePose(const mrpt::poses::CPose2D& p)
{
	return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.phi());
}
}  // namespace

double semanticLogLikelihood(
	const WallIndex& index, const TSemanticLikelihoodOptions& opt, const GeoOrigin& origin,
	const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
	LikelihoodBreakdown* breakdown, const LandmarkIndex* landmarks)
{
	opt.validate();
	if (!finitePose(robotPose))
	{
		LikelihoodBreakdown b;
		b.total = kUnusablePoseLogLikelihood;
		if (breakdown) *breakdown = b;
		return b.total;
	}
	const double phi = robotPose.phi();
	const PlanarPose pose{robotPose.x(), robotPose.y(), phi, std::cos(phi), std::sin(phi)};
	ScanCache& cache = threadScanCache();
	const BeamCosts costs(opt, obs);
	collectRaysFor(opt, obs, phi, costs, cache);
	return scorePose(index, opt, origin, obs, pose, costs, cache, landmarks, breakdown);
}

void semanticLogLikelihoodTranslated(const WallIndex& index, const TSemanticLikelihoodOptions& opt,
	const GeoOrigin& origin, const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
	const mrpt::math::TPoint2D* translations, std::size_t count, double* out, const LandmarkIndex* landmarks)
{
	opt.validate();
	// One heading for all the poses: its trigonometry and the rays' directions are shared.
	const bool usable = finitePose(robotPose);
	const double phi = robotPose.phi();
	const double c = std::cos(phi), s = std::sin(phi);
	ScanCache& cache = threadScanCache();
	const BeamCosts costs(opt, obs);
	bool raysCollected = false;
	for (std::size_t k = 0; k < count; ++k)
	{
		const double x = robotPose.x() + translations[k].x, y = robotPose.y() + translations[k].y;
		if (!usable || !std::isfinite(x) || !std::isfinite(y))
		{
			out[k] = kUnusablePoseLogLikelihood;
			continue;
		}
		if (!raysCollected) collectRaysFor(opt, obs, phi, costs, cache), raysCollected = true;
		out[k] = scorePose(index, opt, origin, obs, PlanarPose{x, y, phi, c, s}, costs, cache, landmarks, nullptr);
	}
}
}  // namespace spf
