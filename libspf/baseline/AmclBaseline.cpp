#include "libspf/baseline/AmclBaseline.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "libspf/core/Error.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
namespace
{
double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double threadCpuSeconds()
{
	timespec ts{};
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Particle
{
	mrpt::math::TPose2D pose;
	double weight = 0;
};

// amcl's kd-tree bins (pf_kdtree.c): 0.5 m x 0.5 m x 10 deg, keys floor(v / size), the heading
// not wrapped (as in amcl).
struct BinKey
{
	long long x, y, a;
	bool operator==(const BinKey& o) const { return x == o.x && y == o.y && a == o.a; }
};
struct BinHash
{
	std::size_t operator()(const BinKey& k) const
	{
		return std::hash<long long>()(k.x * 73856093LL ^ k.y * 19349663LL ^ k.a * 83492791LL);
	}
};
BinKey binOf(const mrpt::math::TPose2D& p)
{
	constexpr double kXY = 0.5, kA = 10.0 * M_PI / 180.0;
	return {static_cast<long long>(std::floor(p.x / kXY)), static_cast<long long>(std::floor(p.y / kXY)),
			static_cast<long long>(std::floor(p.phi / kA))};
}

// pf_cluster_stats + amcl's choice of hypothesis: bins adjacent in all three keys (26-neighbourhood)
// form a cluster; the estimate is the weighted mean of the heaviest cluster.
mrpt::math::TPose2D heaviestClusterMean(const std::vector<Particle>& set)
{
	std::unordered_map<BinKey, int, BinHash> label;
	for (const auto& p : set) label.emplace(binOf(p.pose), -1);
	int clusters = 0;
	std::vector<BinKey> stack;
	for (auto& [key, lab] : label)
	{
		if (lab >= 0) continue;
		lab = clusters;
		stack.assign(1, key);
		while (!stack.empty())
		{
			const BinKey k = stack.back();
			stack.pop_back();
			for (long long dx = -1; dx <= 1; ++dx)
				for (long long dy = -1; dy <= 1; ++dy)
					for (long long da = -1; da <= 1; ++da)
					{
						auto it = label.find({k.x + dx, k.y + dy, k.a + da});
						if (it == label.end() || it->second >= 0) continue;
						it->second = clusters;
						stack.push_back(it->first);
					}
		}
		++clusters;
	}
	struct Acc
	{
		double w = 0, x = 0, y = 0, c = 0, s = 0;
	};
	std::vector<Acc> acc(static_cast<std::size_t>(clusters));
	for (const auto& p : set)
	{
		Acc& a = acc[static_cast<std::size_t>(label.at(binOf(p.pose)))];
		a.w += p.weight;
		a.x += p.weight * p.pose.x;
		a.y += p.weight * p.pose.y;
		a.c += p.weight * std::cos(p.pose.phi);
		a.s += p.weight * std::sin(p.pose.phi);
	}
	const Acc& best = *std::max_element(acc.begin(), acc.end(), [](const Acc& a, const Acc& b) { return a.w < b.w; });
	if (!(best.w > 0)) return set.front().pose;
	return {best.x / best.w, best.y / best.w, std::atan2(best.s, best.c)};
}

// Where and how the filter starts.
struct Start
{
	std::size_t frame = 0;
	double x = 0, y = 0, sigmaX = 0, sigmaY = 0;
	std::optional<double> yawDeg;
	double yawSigmaDeg = 0;
};

Start findStart(const std::vector<RawlogFrame>& frames, const AmclOptions& opts)
{
	Start s;
	s.yawDeg = opts.initYawDeg;
	s.yawSigmaDeg = opts.initYawSigmaDeg;
	s.frame = frames.size();
	if (opts.init == AmclOptions::Init::Gps)
	{
		if (!opts.origin) throw Error("amcl: GPS start needs the map's georeference (--origin or --map)");
		bool haveFirst = false;
		double x0 = 0, y0 = 0;
		const bool headingFromTrack = !opts.initYawDeg && opts.gpsHeadingDistance > 0;
		for (std::size_t i = 0; i < frames.size(); ++i)
		{
			if (!frames[i].gps) continue;
			const auto fix = readGpsFix(*frames[i].gps, opts.gpsUere);
			if (!fix) continue;
			const auto p = opts.origin->toLocal(fix->position);
			if (!haveFirst)
			{
				haveFirst = true;
				x0 = p.x;
				y0 = p.y;
			}
			const double chord = std::hypot(p.x - x0, p.y - y0);
			if (headingFromTrack && chord < opts.gpsHeadingDistance) continue;
			s.x = p.x;
			s.y = p.y;
			s.sigmaX = s.sigmaY = fix->sigma_m;
			s.frame = i;
			if (headingFromTrack)
			{
				s.yawDeg = std::atan2(p.y - y0, p.x - x0) * 180.0 / M_PI;
				s.yawSigmaDeg = std::atan2(2.0 * fix->sigma_m, chord) * 180.0 / M_PI;
			}
			break;
		}
		if (s.frame == frames.size())
			throw Error(
				headingFromTrack ? "amcl: the GPS track never moves " + std::to_string(opts.gpsHeadingDistance) +
									   " m from its first fix (needed for the initial heading; see --init-yaw)"
								 : std::string("amcl: the rawlog has no GPS fix to start from"));
		return s;
	}
	for (s.frame = 0; s.frame < frames.size() && !frames[s.frame].scan; ++s.frame)
	{
	}
	if (opts.init == AmclOptions::Init::Pose)
	{
		if (!(opts.poseSigmaX >= 0 && opts.poseSigmaY >= 0 && opts.initYawSigmaDeg >= 0))
			throw Error("amcl: --init-pose standard deviations must be >= 0");
		s.x = opts.poseX;
		s.y = opts.poseY;
		s.sigmaX = opts.poseSigmaX;
		s.sigmaY = opts.poseSigmaY;
		s.yawDeg = opts.poseYawDeg;
		return s;
	}
	if (!(opts.boxX1 > opts.boxX0 && opts.boxY1 > opts.boxY0)) throw Error("amcl: empty initialisation box");
	s.x = 0.5 * (opts.boxX0 + opts.boxX1);
	s.y = 0.5 * (opts.boxY0 + opts.boxY1);
	return s;
}

class Filter
{
   public:
	Filter(const AmclLikelihoodField& field, const AmclOptions& o, std::mt19937_64& rng)
		: m_field(field), m_o(o), m_rng(rng)
	{
	}

	void init(const Start& s)
	{
		std::normal_distribution<double> n01(0.0, 1.0);
		std::uniform_real_distribution<double> u01(0.0, 1.0);
		m_set.resize(m_o.maxParticles);
		for (auto& p : m_set)
		{
			double x, y;
			if (m_o.init == AmclOptions::Init::Box)
			{
				x = m_o.boxX0 + (m_o.boxX1 - m_o.boxX0) * u01(m_rng);
				y = m_o.boxY0 + (m_o.boxY1 - m_o.boxY0) * u01(m_rng);
			}
			else
			{
				x = s.x + s.sigmaX * n01(m_rng);
				y = s.y + s.sigmaY * n01(m_rng);
			}
			const double yaw =
				s.yawDeg ? (*s.yawDeg + s.yawSigmaDeg * n01(m_rng)) * M_PI / 180.0 : -M_PI + 2 * M_PI * u01(m_rng);
			p.pose = {x, y, wrapAngle(yaw)};
			p.weight = 1.0 / static_cast<double>(m_set.size());
		}
		m_wSlow = m_wFast = 0;
		m_estimate = heaviestClusterMean(m_set);
	}

	void predict(const mrpt::math::TPose2D& increment)
	{
		const auto m = decomposeDiffMotion(increment, m_o.alphas);
		for (auto& p : m_set) sampleDiffMotion(p.pose, m, m_rng);
	}

	// pf_update_sensor: weights times the likelihood, normalised; w_slow / w_fast follow the
	// average unnormalised weight.
	void weigh(const LikelihoodFieldBeams& beams, const std::optional<GpsFix>& fix, const mrpt::math::TPoint2D& fixXY)
	{
		double total = 0;
		const double gpsDenom = fix ? 2.0 * fix->sigma_m * fix->sigma_m : 1.0;
		for (auto& p : m_set)
		{
			double l = m_field.scanLikelihood(beams, p.pose);
			if (fix)
			{
				const double dx = p.pose.x - fixXY.x, dy = p.pose.y - fixXY.y;
				l *= std::exp(-(dx * dx + dy * dy) / gpsDenom);
			}
			p.weight *= l;
			total += p.weight;
		}
		if (total > 0)
		{
			const double wAvg = total / static_cast<double>(m_set.size());
			for (auto& p : m_set) p.weight /= total;
			m_wSlow = m_wSlow == 0 ? wAvg : m_wSlow + m_o.recoveryAlphaSlow * (wAvg - m_wSlow);
			m_wFast = m_wFast == 0 ? wAvg : m_wFast + m_o.recoveryAlphaFast * (wAvg - m_wFast);
		}
		else
			for (auto& p : m_set) p.weight = 1.0 / static_cast<double>(m_set.size());
	}

	// pf_update_resample: KLD sampling from the cumulative weights, random particles with
	// probability max(0, 1 - w_fast / w_slow); the estimate is refreshed.
	std::size_t resample()
	{
		const double wDiff = m_wSlow > 0 ? std::max(0.0, 1.0 - m_wFast / m_wSlow) : 0.0;
		m_cumulative.resize(m_set.size() + 1);
		m_cumulative[0] = 0;
		for (std::size_t i = 0; i < m_set.size(); ++i) m_cumulative[i + 1] = m_cumulative[i] + m_set[i].weight;
		m_bins.clear();
		m_next.clear();
		std::uniform_real_distribution<double> u01(0.0, 1.0);
		const auto& freeCells = m_field.freeCells();
		std::size_t random = 0;
		while (m_next.size() < m_o.maxParticles)
		{
			Particle b;
			if (wDiff > 0 && u01(m_rng) < wDiff && !freeCells.empty())
			{
				const std::size_t c = freeCells[std::uniform_int_distribution<std::size_t>(0, freeCells.size() - 1)(m_rng)];
				b.pose = {m_field.cellX(c), m_field.cellY(c), -M_PI + 2 * M_PI * u01(m_rng)};
				++random;
			}
			else
			{
				const double r = u01(m_rng) * m_cumulative.back();
				const auto it = std::upper_bound(m_cumulative.begin() + 1, m_cumulative.end(), r);
				const std::size_t i = std::min<std::size_t>(m_set.size() - 1, static_cast<std::size_t>(it - m_cumulative.begin()) - 1);
				b.pose = m_set[i].pose;
			}
			b.weight = 1.0;
			m_next.push_back(b);
			m_bins.insert(binOf(b.pose));
			if (m_next.size() > kldSampleLimit(m_bins.size(), m_o)) break;
		}
		// amcl: "Reset averages, to avoid spiraling off into complete randomness."
		if (wDiff > 0) m_wSlow = m_wFast = 0;
		for (auto& p : m_next) p.weight = 1.0 / static_cast<double>(m_next.size());
		m_set.swap(m_next);
		m_estimate = heaviestClusterMean(m_set);
		return random;
	}

	std::size_t size() const { return m_set.size(); }
	const mrpt::math::TPose2D& estimate() const { return m_estimate; }

   private:
	const AmclLikelihoodField& m_field;
	const AmclOptions& m_o;
	std::mt19937_64& m_rng;
	std::vector<Particle> m_set, m_next;
	std::vector<double> m_cumulative;
	std::unordered_set<BinKey, BinHash> m_bins;
	double m_wSlow = 0, m_wFast = 0;
	mrpt::math::TPose2D m_estimate;
};
}  // namespace

AmclOptions AmclOptions::ros1()
{
	AmclOptions o;
	o.minParticles = 100;
	o.maxParticles = 5000;
	o.pfErr = 0.01;
	o.pfZ = 0.99;
	o.laser.maxBeams = 30;
	o.laser.zHit = 0.95;
	o.laser.zRand = 0.05;
	o.updateMinD = 0.2;
	o.updateMinA = M_PI / 6;
	o.resampleInterval = 2;
	return o;
}

void setInitPose(AmclOptions& o, const std::vector<double>& pose)
{
	if (pose.size() != 3 && pose.size() != 6)
		throw Error("amcl: the initial pose is x,y,yaw_deg or x,y,yaw_deg,sx,sy,syaw_deg (" + std::to_string(pose.size()) + " values given)");
	o.init = AmclOptions::Init::Pose;
	o.poseX = pose[0];
	o.poseY = pose[1];
	o.poseYawDeg = pose[2];
	if (pose.size() == 6)
	{
		o.poseSigmaX = pose[3];
		o.poseSigmaY = pose[4];
		o.initYawSigmaDeg = pose[5];
	}
}

std::size_t kldSampleLimit(std::size_t k, const AmclOptions& o)
{
	if (k <= 1) return o.maxParticles;
	const double b = 2.0 / (9.0 * static_cast<double>(k - 1));
	const double x = 1.0 - b + std::sqrt(b) * o.pfZ;
	const double n = std::ceil(static_cast<double>(k - 1) / (2.0 * o.pfErr) * x * x * x);
	return std::clamp<std::size_t>(static_cast<std::size_t>(n), o.minParticles, o.maxParticles);
}

namespace
{
void checkAmclInput(const std::vector<RawlogFrame>& frames, const AmclOptions& opts)
{
	if (opts.minParticles == 0 || opts.maxParticles < opts.minParticles)
		throw Error("amcl: need 0 < min_particles <= max_particles");
	if (opts.resampleInterval == 0) throw Error("amcl: resample_interval must be >= 1");
	if (!(opts.pfErr > 0)) throw Error("amcl: pf_err must be > 0");
	if (!(opts.odomRotationScale > 0)) throw Error("amcl: the odometry rotation scale must be > 0");
	if (opts.gnss && !opts.origin) throw Error("amcl + GNSS needs the map's georeference (--origin or --map)");
	if (std::none_of(frames.begin(), frames.end(), [](const RawlogFrame& f) { return bool(f.scan); }))
		throw Error("amcl: the rawlog has no LiDAR scan");
	if (std::none_of(frames.begin(), frames.end(), [](const RawlogFrame& f) { return bool(f.odometry); }))
		throw Error("amcl: the rawlog has no odometry (label ODOMETRY)");
}

// The result's description of the start.
void recordStart(const Start& start, const std::vector<RawlogFrame>& frames, AmclResult& res)
{
	res.frames = frames.size();
	res.initX = start.x;
	res.initY = start.y;
	res.initSigma = std::max(start.sigmaX, start.sigmaY);
	if (start.yawDeg)
	{
		res.initYawDeg = *start.yawDeg;
		res.initYawSigmaDeg = start.yawSigmaDeg;
	}
	if (start.frame < frames.size()) res.initStamp = frames[start.frame].stamp();
}

// The odometry the filter follows: the recorded one, or its increments with the rotation scaled.
struct OdometryTrack
{
	std::optional<mrpt::poses::CPose2D> odom;  // latest odometry
	std::optional<mrpt::poses::CPose2D> rawOdom;  // the recorded odometry, for the rotation scale

	void add(const mrpt::poses::CPose2D& raw, double rotationScale)
	{
		if (!odom || rotationScale == 1.0)
			odom = raw;
		else
		{
			const mrpt::poses::CPose2D inc = raw - *rawOdom;
			*odom = *odom + mrpt::poses::CPose2D(inc.x(), inc.y(), inc.phi() * rotationScale);
		}
		rawOdom = raw;
	}
};

// amcl's update rule: the first scan is weighed without a motion step; later ones once the
// odometry-frame change since the last update exceeds a threshold on one axis, after predicting it.
bool predictIfMoved(
	Filter& pf, const AmclOptions& opts, const mrpt::poses::CPose2D& odom,
	std::optional<mrpt::poses::CPose2D>& pfOdom, mrpt::poses::CPose2D& odomAtEstimate)
{
	if (!pfOdom)
	{
		pfOdom = odom;
		odomAtEstimate = odom;
		return true;
	}
	const double dx = odom.x() - pfOdom->x(), dy = odom.y() - pfOdom->y();
	const double da = wrapAngle(odom.phi() - pfOdom->phi());
	const bool update =
		std::abs(dx) > opts.updateMinD || std::abs(dy) > opts.updateMinD || std::abs(da) > opts.updateMinA;
	if (update)
	{
		const mrpt::poses::CPose2D inc = odom - *pfOdom;  // in the frame of the last pose
		pf.predict(mrpt::math::TPose2D(inc.x(), inc.y(), inc.phi()));
		pfOdom = odom;
	}
	return update;
}

// The frame's GNSS fix in map coordinates, when GNSS is used and the frame has a valid one.
std::optional<GpsFix> frameFix(const RawlogFrame& f, const AmclOptions& opts, mrpt::math::TPoint2D& fixXY)
{
	if (!opts.gnss || !f.gps) return std::nullopt;
	std::optional<GpsFix> fix = readGpsFix(*f.gps, opts.gpsUere);
	if (fix)
	{
		const auto p = opts.origin->toLocal(fix->position);
		fixXY = {p.x, p.y};
	}
	return fix;
}
}  // namespace

AmclResult runAmcl(
	const mrpt::maps::COccupancyGridMap2D& grid, const std::vector<RawlogFrame>& frames, const AmclOptions& opts,
	void (*progress)(std::size_t, std::size_t))
{
	checkAmclInput(frames, opts);
	AmclResult res;
	const Start start = findStart(frames, opts);
	recordStart(start, frames, res);

	const auto t0 = std::chrono::steady_clock::now();
	const double cpu0 = threadCpuSeconds();
	const AmclLikelihoodField field(grid, opts.laser);
	std::mt19937_64 rng(opts.seed);
	Filter pf(field, opts, rng);
	pf.init(start);

	LikelihoodFieldBeams beams;
	OdometryTrack track;
	std::optional<mrpt::poses::CPose2D> pfOdom;	 // odometry at the last filter update
	mrpt::poses::CPose2D odomAtEstimate;  // odometry when the estimate was last refreshed
	mrpt::poses::CPose2D estimate(pf.estimate());
	unsigned resampleCount = 0;
	double particleSum = 0;
	res.minParticles = res.maxParticles = pf.size();
	for (std::size_t i = 0; i < frames.size(); ++i)
	{
		const auto& f = frames[i];
		if (f.odometry) track.add(f.odometry->odometry, opts.odomRotationScale);
		const auto& odom = track.odom;
		if (i < start.frame || !f.scan || !odom) continue;

		if (predictIfMoved(pf, opts, *odom, pfOdom, odomAtEstimate))
		{
			field.selectBeams(*f.scan, beams);
			mrpt::math::TPoint2D fixXY;
			const std::optional<GpsFix> fix = frameFix(f, opts, fixXY);
			if (fix) ++res.gnssUpdates;
			res.particleUpdates += pf.size();
			particleSum += static_cast<double>(pf.size());
			pf.weigh(beams, fix, fixXY);
			++res.updates;
			if (++resampleCount % opts.resampleInterval == 0 || res.updates == 1)
			{
				if (resampleCount % opts.resampleInterval == 0)
				{
					res.randomParticles += pf.resample();
					++res.resamplings;
				}
				estimate = mrpt::poses::CPose2D(pf.estimate());
				odomAtEstimate = *odom;
			}
			res.minParticles = std::min(res.minParticles, pf.size());
			res.maxParticles = std::max(res.maxParticles, pf.size());
		}
		// Between refreshes the estimate follows the odometry (amcl's map -> odom transform).
		const mrpt::poses::CPose2D now = estimate + (*odom - odomAtEstimate);
		res.trajectory.push_back(TumPose::planar(f.stamp(), now.x(), now.y(), now.phi()));
		if (progress && (i + 1) % 100 == 0) progress(i + 1, frames.size());
	}
	if (res.updates == 0) throw Error("amcl: no filter update (no scan with odometry after the start)");
	res.meanParticles = particleSum / static_cast<double>(res.updates);
	res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
	res.cpuSeconds = threadCpuSeconds() - cpu0;
	return res;
}
}  // namespace spf
