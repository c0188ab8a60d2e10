#include "libspf/baseline/AmclBaseline.h"

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "libspf/core/Error.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
namespace
{
mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motionModel(const AmclOptions& o)
{
	// MRPT's Gaussian odometry model (std growing linearly with the translation and rotation of
	// the increment, SI units) with ROS amcl's magnitudes. MRPT's Thrun sampler is not used: it
	// takes the first rotation from atan2 of the translation even when that is ~0 or backwards
	// (ROS amcl guards both), which scatters the particles at every turn on the spot.
	mrpt::obs::CActionRobotMovement2D::TMotionModelOptions m;
	m.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
	m.gaussianModel.a1 = o.alpha3;	// translation from translation [m/m]
	m.gaussianModel.a2 = o.alpha4;	// translation from rotation [m/rad]
	m.gaussianModel.a3 = o.alpha2;	// rotation from translation [rad/m]
	m.gaussianModel.a4 = o.alpha1;	// rotation from rotation [rad/rad]
	return m;
}

void configureLikelihood(mrpt::maps::COccupancyGridMap2D& grid, const AmclOptions& o, std::size_t beams)
{
	auto& lo = grid.likelihoodOptions;
	lo.likelihoodMethod = mrpt::maps::COccupancyGridMap2D::lmLikelihoodField_Thrun;
	lo.LF_stdHit = static_cast<float>(o.sigmaHit);
	lo.LF_zHit = static_cast<float>(o.zHit);
	lo.LF_zRandom = static_cast<float>(o.zRandom);
	lo.LF_maxCorrsDistance = static_cast<float>(o.likelihoodMaxDist);
	// ROS amcl evaluates max_beams beams evenly spread over the scan.
	lo.LF_decimation = static_cast<uint32_t>(std::max<std::size_t>(1, (beams + o.maxBeams - 1) / o.maxBeams));
	lo.enableLikelihoodCache = true;
}

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

AmclResult runAmcl(
	const mrpt::maps::COccupancyGridMap2D::Ptr& grid, const std::vector<RawlogFrame>& frames, const AmclOptions& opts,
	void (*progress)(std::size_t, std::size_t))
{
	if (!grid) throw Error("amcl: no occupancy grid");
	if (opts.minParticles == 0 || opts.maxParticles < opts.minParticles)
		throw Error("amcl: need 0 < min particles <= max particles");
	const auto t0 = std::chrono::steady_clock::now();
	AmclResult res;
	res.frames = frames.size();

	// --- where and when to start
	std::size_t start = frames.size();
	double cx = 0, cy = 0, sigma = 0;
	std::optional<double> yawDeg = opts.initYawDeg;
	double yawSigmaDeg = opts.initYawSigmaDeg;
	if (opts.init == AmclOptions::Init::Gps)
	{
		if (!opts.origin) throw Error("amcl: GPS initialisation needs the map's georeference (--origin or --map)");
		bool haveFirst = false;
		double x0 = 0, y0 = 0;
		for (std::size_t i = 0; i < frames.size() && start == frames.size(); ++i)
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
			const bool headingFromTrack = !opts.initYawDeg && opts.gpsHeadingDistance > 0;
			if (headingFromTrack && chord < opts.gpsHeadingDistance) continue;
			cx = p.x;
			cy = p.y;
			sigma = fix->sigma_m;
			start = i;
			if (headingFromTrack)
			{
				yawDeg = std::atan2(p.y - y0, p.x - x0) * 180.0 / M_PI;
				yawSigmaDeg = std::atan2(2.0 * sigma, chord) * 180.0 / M_PI;
			}
		}
		if (start == frames.size())
			throw Error(
				opts.gpsHeadingDistance > 0 && !opts.initYawDeg
					? "amcl: the GPS track never moves " + std::to_string(opts.gpsHeadingDistance) +
						  " m from its first fix (needed for the initial heading; see --init-yaw)"
					: std::string("amcl: the rawlog has no GPS fix to initialise from"));
	}
	else
	{
		if (!(opts.boxX1 > opts.boxX0 && opts.boxY1 > opts.boxY0)) throw Error("amcl: empty initialisation box");
		for (start = 0; start < frames.size() && !frames[start].scan; ++start)
		{
		}
		cx = 0.5 * (opts.boxX0 + opts.boxX1);
		cy = 0.5 * (opts.boxY0 + opts.boxY1);
	}
	res.initX = cx;
	res.initY = cy;
	res.initSigma = sigma;
	if (yawDeg)
	{
		res.initYawDeg = *yawDeg;
		res.initYawSigmaDeg = yawSigmaDeg;
	}
	if (start < frames.size()) res.initStamp = frames[start].stamp();

	// --- the filter
	std::size_t beams = 0;
	for (const auto& f : frames)
		if (f.scan)
		{
			beams = f.scan->getScanSize();
			break;
		}
	if (beams == 0) throw Error("amcl: the rawlog has no LiDAR scan");
	if (std::none_of(frames.begin(), frames.end(), [](const RawlogFrame& f) { return bool(f.odometry); }))
		throw Error("amcl: the rawlog has no odometry (label ODOMETRY)");
	configureLikelihood(*grid, opts, beams);

	// MRPT's particle filter draws from its global generator: replace it by a freshly seeded one
	// for reproducible runs (randomize() alone keeps the normal distribution's cached spare
	// value from whatever ran before).
	mrpt::random::getRandomGenerator() = mrpt::random::CRandomGenerator(static_cast<uint32_t>(opts.seed));
	std::mt19937_64 rng(opts.seed);

	mrpt::slam::CMonteCarloLocalization2D pdf(opts.maxParticles);
	pdf.options.metricMap = grid;
	pdf.options.KLD_params.KLD_minSampleSize = opts.minParticles;
	pdf.options.KLD_params.KLD_maxSampleSize = opts.maxParticles;
	pdf.options.KLD_params.KLD_epsilon = opts.kldEpsilon;
	pdf.options.KLD_params.KLD_delta = opts.kldDelta;
	pdf.options.KLD_params.KLD_binSize_XY = opts.kldBinXY;
	pdf.options.KLD_params.KLD_binSize_PHI = opts.kldBinPhiDeg * M_PI / 180.0;

	// Initial particles (ROS amcl starts with max_particles around the initial pose).
	{
		std::normal_distribution<double> gauss(0.0, 1.0);
		std::uniform_real_distribution<double> unit(0.0, 1.0);
		for (auto& part : pdf.m_particles)
		{
			double x, y;
			if (opts.init == AmclOptions::Init::Gps)
			{
				x = cx + sigma * gauss(rng);
				y = cy + sigma * gauss(rng);
			}
			else
			{
				x = opts.boxX0 + (opts.boxX1 - opts.boxX0) * unit(rng);
				y = opts.boxY0 + (opts.boxY1 - opts.boxY0) * unit(rng);
			}
			const double yaw = yawDeg ? (*yawDeg + yawSigmaDeg * gauss(rng)) * M_PI / 180.0
									  : -M_PI + 2 * M_PI * unit(rng);
			part.d = mrpt::math::TPose2D(x, y, wrapAngle(yaw));
			part.log_w = 0;
		}
	}

	mrpt::bayes::CParticleFilter pf;
	pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
	pf.m_options.adaptiveSampleSize = true;
	pf.m_options.resamplingMethod = mrpt::bayes::CParticleFilter::prMultinomial;	// required by KLD
	pf.m_options.BETA = 0.5;
	pf.m_options.sampleSize = opts.maxParticles;
	pf.setVerbosityLevel(mrpt::system::LVL_ERROR);
	const auto motion = motionModel(opts);

	std::optional<mrpt::poses::CPose2D> lastOdo;
	mrpt::poses::CPose2D pending;  // odometry since the last filter update
	mrpt::poses::CPose2D estimate;
	bool first = true;
	double particleSum = 0;
	res.minParticles = pdf.size();
	res.maxParticles = pdf.size();
	for (std::size_t i = 0; i < frames.size(); ++i)
	{
		const auto& f = frames[i];
		if (f.odometry)
		{
			if (lastOdo && i > start) pending = pending + (f.odometry->odometry - *lastOdo);
			lastOdo = f.odometry->odometry;
		}
		if (i < start || !f.scan) continue;

		const bool moved = std::hypot(pending.x(), pending.y()) >= opts.updateMinD ||
						   std::abs(pending.phi()) >= opts.updateMinA;
		if (first || moved)
		{
			mrpt::obs::CActionCollection actions;
			mrpt::obs::CActionRobotMovement2D act;
			act.timestamp = f.timestamp;
			act.computeFromOdometry(pending, motion);
			actions.insert(act);
			mrpt::obs::CSensoryFrame sf;
			sf.insert(f.scan);
			pf.executeOn(pdf, &actions, &sf);
			pending = mrpt::poses::CPose2D();
			estimate = pdf.getMeanVal();
			first = false;
			++res.updates;
			particleSum += static_cast<double>(pdf.size());
			res.minParticles = std::min(res.minParticles, pdf.size());
			res.maxParticles = std::max(res.maxParticles, pdf.size());
		}
		// Between updates the estimate follows the odometry (like amcl's odom -> map transform).
		const mrpt::poses::CPose2D now = estimate + pending;
		res.trajectory.push_back(TumPose::planar(f.stamp(), now.x(), now.y(), now.phi()));
		if (progress && (i + 1) % 100 == 0) progress(i + 1, frames.size());
	}
	if (res.updates == 0) throw Error("amcl: no filter update (no scan after initialisation)");
	res.meanParticles = particleSum / static_cast<double>(res.updates);
	res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
	return res;
}
}  // namespace spf
