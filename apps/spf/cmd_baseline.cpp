// `spf baseline gps|amcl`: the comparison methods, run by our own tools on the same rawlogs as
// the localiser. See docs/evaluation.md.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "CommandRegistry.h"
#include "MapInput.h"
#include "libspf/baseline/AmclBaseline.h"
#include "libspf/baseline/GpsBaseline.h"
#include "libspf/baseline/OccupancyGridBuilder.h"
#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"

namespace
{
void makeOutputDir(const std::string& dir)
{
	std::error_code ec;
	std::filesystem::create_directories(dir, ec);
	if (ec) throw spf::Error(dir + ": cannot create output directory: " + ec.message());
}

void writeJson(const std::string& path, const nlohmann::json& j)
{
	spf::writeFileAtomically(path, j.dump(2) + "\n");
}

std::vector<spf::RawlogFrame> readFrames(const std::string& rawlog)
{
	std::fprintf(stderr, "reading %s ...\n", rawlog.c_str());
	auto frames = spf::readRawlogFrames(rawlog);
	if (frames.empty()) throw spf::Error(rawlog + ": no observations");
	std::fprintf(stderr, "  %zu frames\n", frames.size());
	return frames;
}

// ---------------------------------------------------------------- baseline gps
struct GpsArgs
{
	std::string rawlog, map, surveyConfig, origin, out;
	double uere = 1.0;
};

void runGps(const GpsArgs& a)
{
	const auto origin = spf::cli::originFrom(a.origin, a.map, a.surveyConfig);
	if (!origin) throw spf::Error("baseline gps: give the map frame with --map MAP or --origin lat,lon");
	const auto frames = readFrames(a.rawlog);
	const auto r = spf::gpsBaseline(frames, *origin, a.uere);
	makeOutputDir(a.out);
	const std::string tum = a.out + "/trajectory.tum";
	spf::writeTum(tum, r.trajectory, {"spf baseline gps: degraded GPS fixes of " + a.rawlog + " in the map frame"});
	double meanSigma = 0;
	for (double s : r.sigma) meanSigma += s;
	meanSigma /= static_cast<double>(r.sigma.size());
	writeJson(
		a.out + "/summary.json",
		{{"method", "gps"},
		 {"rawlog", a.rawlog},
		 {"frames", r.frames},
		 {"gps_observations", r.gpsObservations},
		 {"fixes", r.trajectory.size()},
		 {"without_fix", r.withoutFix},
		 {"mean_stated_sigma_m", meanSigma},
		 {"origin", {{"lat_deg", origin->latDeg()}, {"lon_deg", origin->lonDeg()}, {"height_m", origin->heightM()}}}});
	std::printf(
		"GPS baseline: %zu fixes of %zu frames (%zu GPS observations without a fix), mean stated sigma %.2f m\n"
		"written: %s, %s/summary.json\n",
		r.trajectory.size(), r.frames, r.withoutFix, meanSigma, tum.c_str(), a.out.c_str());
}

// ---------------------------------------------------------------- baseline amcl
// nav2_amcl's parameters as options: each starts from the chosen preset (--defaults) unless
// given on the command line.
struct AmclParam
{
	std::shared_ptr<double> value = std::make_shared<double>(0);
	CLI::Option* option = nullptr;
	std::function<void(spf::AmclOptions&, double)> apply;
};

struct AmclArgs
{
	std::string grid, rawlog, map, surveyConfig, origin, out, defaults = "nav2";
	spf::AmclOptions opts;	// start, seed, GNSS (the parameters come from `params`)
	bool initGps = false;
	std::vector<double> box, pose;
	double initYaw = std::nan("");
	std::vector<AmclParam> params;
};

void amclProgress(std::size_t done, std::size_t total)
{
	std::fprintf(stderr, "\r  amcl: frame %zu / %zu", done, total);
	if (done == total) std::fprintf(stderr, "\n");
}

std::string startDescription(const spf::AmclOptions& o, const spf::AmclResult& r)
{
	char buf[256];
	if (o.init == spf::AmclOptions::Init::Gps)
		std::snprintf(
			buf, sizeof buf, "from the GPS: fix (%.2f, %.2f) +- %.2f m, heading %s", r.initX, r.initY, r.initSigma,
			!r.initYawDeg ? "unknown (uniform)"
			: o.initYawDeg ? "given (--init-yaw)"
						   : "of the GPS track chord");
	else if (o.init == spf::AmclOptions::Init::Pose)
		std::snprintf(
			buf, sizeof buf, "from a known pose (--init-pose): (%.2f, %.2f, %.1f deg) +- (%.2f, %.2f m, %.1f deg)", o.poseX,
			o.poseY, o.poseYawDeg, o.poseSigmaX, o.poseSigmaY, o.initYawSigmaDeg);
	else
		std::snprintf(buf, sizeof buf, "uniform in the box x [%.2f, %.2f], y [%.2f, %.2f]", o.boxX0, o.boxX1, o.boxY0, o.boxY1);
	return buf;
}

// The AMCL options from the command line: the defaults' preset, the options given, the start.
spf::AmclOptions amclOptionsFrom(const AmclArgs& a, const spf::GridInfo& info)
{
	spf::AmclOptions o = a.defaults == "ros1" ? spf::AmclOptions::ros1() : spf::AmclOptions{};
	for (const auto& p : a.params)
		if (p.option->count() > 0) p.apply(o, *p.value);
	o.seed = a.opts.seed;
	o.gnss = a.opts.gnss;
	o.gpsUere = a.opts.gpsUere;
	o.gpsHeadingDistance = a.opts.gpsHeadingDistance;
	o.initYawSigmaDeg = a.opts.initYawSigmaDeg;
	o.odomRotationScale = a.opts.odomRotationScale;
	if (!std::isnan(a.initYaw)) o.initYawDeg = a.initYaw;
	if (int(!a.box.empty()) + int(!a.pose.empty()) + int(a.initGps) > 1)
		throw spf::Error("baseline amcl: give one of --init-gps, --init-pose, --init-box");
	if (!a.box.empty())
	{
		if (a.box.size() != 4) throw spf::Error("baseline amcl: --init-box takes XMIN XMAX YMIN YMAX");
		o.init = spf::AmclOptions::Init::Box;
		o.boxX0 = a.box[0];
		o.boxX1 = a.box[1];
		o.boxY0 = a.box[2];
		o.boxY1 = a.box[3];
	}
	else if (!a.pose.empty())
		spf::setInitPose(o, a.pose);
	else
		o.init = spf::AmclOptions::Init::Gps;
	if (o.init == spf::AmclOptions::Init::Gps || o.gnss)
	{
		o.origin = spf::cli::originFrom(a.origin, a.map, a.surveyConfig);
		if (!o.origin) o.origin = info.origin;
		if (!o.origin)
			throw spf::Error(
				"baseline amcl: the GPS start and --gnss need the map frame: --map, --origin, or a grid built with one");
	}

	return o;
}

nlohmann::json amclSummary(const AmclArgs& a, const spf::AmclOptions& o, const spf::AmclResult& r,
	const spf::GridInfo& info, const std::string& method, const std::string& start, const std::string& mapping,
	std::optional<double> gridShare)
{
	nlohmann::json j = {
		{"method", method},
		{"defaults", a.defaults},
		{"rawlog", a.rawlog},
		{"grid", a.grid},
		{"grid_source_rawlog", info.sourceRawlog},
		{"grid_mapped_from", mapping},
		{"seed", o.seed},
		{"frames", r.frames},
		{"poses", r.trajectory.size()},
		{"updates", r.updates},
		{"resamplings", r.resamplings},
		{"gnss_updates", r.gnssUpdates},
		{"random_particles", r.randomParticles},
		{"particle_updates", r.particleUpdates},
		{"particles", {{"min", r.minParticles}, {"max", r.maxParticles}, {"mean", r.meanParticles}}},
		{"seconds", r.seconds},
		{"cpu_seconds", r.cpuSeconds},
		{"init",
		 {{"mode",
		   o.init == spf::AmclOptions::Init::Gps	  ? "gps"
		   : o.init == spf::AmclOptions::Init::Pose ? "pose"
													: "box"},
		  {"description", start},
		  {"stamp", r.initStamp},
		  {"x", r.initX},
		  {"y", r.initY},
		  {"sigma_m", r.initSigma}}},
		{"parameters",
		 {{"min_particles", o.minParticles},
		  {"max_particles", o.maxParticles},
		  {"pf_err", o.pfErr},
		  {"pf_z", o.pfZ},
		  {"max_beams", o.laser.maxBeams},
		  {"sigma_hit", o.laser.sigmaHit},
		  {"z_hit", o.laser.zHit},
		  {"z_rand", o.laser.zRand},
		  {"laser_likelihood_max_dist", o.laser.maxDist},
		  {"laser_min_range", o.laser.laserMinRange},
		  {"laser_max_range", o.laser.laserMaxRange},
		  {"alpha1", o.alphas.alpha1},
		  {"alpha2", o.alphas.alpha2},
		  {"alpha3", o.alphas.alpha3},
		  {"alpha4", o.alphas.alpha4},
		  {"update_min_d", o.updateMinD},
		  {"update_min_a", o.updateMinA},
		  {"resample_interval", o.resampleInterval},
		  {"recovery_alpha_slow", o.recoveryAlphaSlow},
		  {"recovery_alpha_fast", o.recoveryAlphaFast},
		  {"gps_heading_distance_m", o.gpsHeadingDistance},
		  {"odom_rotation_scale", o.odomRotationScale}}}};
	if (gridShare) j["grid_share_of_scans"] = *gridShare;
	if (r.initYawDeg)
	{
		j["init"]["yaw_deg"] = *r.initYawDeg;
		j["init"]["yaw_sigma_deg"] = *r.initYawSigmaDeg;
	}
	if (o.init == spf::AmclOptions::Init::Box) j["init"]["box"] = {o.boxX0, o.boxX1, o.boxY0, o.boxY1};
	if (gridShare) j["grid_share_of_scans"] = *gridShare;
	if (r.initYawDeg)
	{
		j["init"]["yaw_deg"] = *r.initYawDeg;
		j["init"]["yaw_sigma_deg"] = *r.initYawSigmaDeg;
	}
	if (o.init == spf::AmclOptions::Init::Box) j["init"]["box"] = {o.boxX0, o.boxX1, o.boxY0, o.boxY1};
	return j;
}

void printAmclReport(const AmclArgs& a, const spf::AmclOptions& o, const spf::AmclResult& r, const std::string& start,
	const std::string& mapping, const std::string& tum)
{
	std::printf(
		"AMCL baseline%s (%s defaults): %zu poses, %zu filter updates (%zu with a GPS fix), particles %zu..%zu "
		"(mean %.0f), %.2f s (%.2f s CPU, %.0f particle updates/s)\n"
		"start: %s\ngrid mapped from %s\n%swritten: %s, %s/summary.json\n",
		o.gnss ? " + GNSS" : "", a.defaults.c_str(), r.trajectory.size(), r.updates, r.gnssUpdates, r.minParticles,
		r.maxParticles, r.meanParticles, r.seconds, r.cpuSeconds,
		r.cpuSeconds > 0 ? double(r.particleUpdates) / r.cpuSeconds : 0.0, start.c_str(), mapping.c_str(),
		o.odomRotationScale != 1.0
			? ("odometry rotation scaled by " + std::to_string(o.odomRotationScale) + " (a calibration, not amcl)\n").c_str()
			: "",
		tum.c_str(),
		a.out.c_str());
}

void runAmclCommand(AmclArgs& a)
{
	spf::GridInfo info;
	auto grid = spf::loadGridDirectory(a.grid, &info);
	if (a.defaults != "nav2" && a.defaults != "ros1")
		throw spf::Error("baseline amcl: --defaults is nav2 or ros1, not '" + a.defaults + "'");
	const spf::AmclOptions o = amclOptionsFrom(a, info);
	const auto frames = readFrames(a.rawlog);
	const auto gridShare = spf::shareOfScansInGrid(frames, info);
	const auto r = spf::runAmcl(*grid, frames, o, &amclProgress);
	std::fprintf(stderr, "\n");
	makeOutputDir(a.out);
	const std::string method = o.gnss ? "amcl+gnss" : "amcl";
	const std::string start = startDescription(o, r);
	const std::string mapping = !gridShare ? "unknown (grid without scan fingerprints)"
								: *gridShare > 0.5
									? "the same recording (" + std::to_string(int(std::lround(100 * *gridShare))) +
										  " % of its scans are in the grid)"
									: "a different recording";
	const std::string tum = a.out + "/trajectory.tum";
	spf::writeTum(
		tum, r.trajectory,
		{"spf baseline " + method + " on " + a.rawlog + " with grid " + a.grid + ", seed " + std::to_string(o.seed),
		 "start: " + start, "grid mapped from " + mapping});
	writeJson(a.out + "/summary.json", amclSummary(a, o, r, info, method, start, mapping, gridShare));
	printAmclReport(a, o, r, start, mapping, tum);
}

void addAmclParam(
	CLI::App* cmd, AmclArgs& a, const std::string& name, const std::string& help,
	std::function<void(spf::AmclOptions&, double)> apply, double nav2, double ros1)
{
	AmclParam p;
	char defaults[96];
	std::snprintf(defaults, sizeof defaults, " [nav2 %g, ros1 %g]", nav2, ros1);
	p.option = cmd->add_option(name, *p.value, help + defaults);
	p.apply = std::move(apply);
	a.params.push_back(std::move(p));
}

void addAmclParams(CLI::App* cmd, AmclArgs& a)
{
	const spf::AmclOptions n2, r1 = spf::AmclOptions::ros1();
	using O = spf::AmclOptions;
	auto u = [](double v) { return static_cast<unsigned>(std::lround(v)); };
	addAmclParam(cmd, a, "--min-particles", "min_particles", [u](O& o, double v) { o.minParticles = u(v); }, n2.minParticles, r1.minParticles);
	addAmclParam(cmd, a, "--max-particles", "max_particles", [u](O& o, double v) { o.maxParticles = u(v); }, n2.maxParticles, r1.maxParticles);
	addAmclParam(cmd, a, "--pf-err", "pf_err (ROS 1: kld_err)", [](O& o, double v) { o.pfErr = v; }, n2.pfErr, r1.pfErr);
	addAmclParam(cmd, a, "--pf-z", "pf_z (ROS 1: kld_z)", [](O& o, double v) { o.pfZ = v; }, n2.pfZ, r1.pfZ);
	addAmclParam(cmd, a, "--alpha1", "rotation noise from rotation (ROS 1: odom_alpha1)", [](O& o, double v) { o.alphas.alpha1 = v; }, n2.alphas.alpha1, r1.alphas.alpha1);
	addAmclParam(cmd, a, "--alpha2", "rotation noise from translation", [](O& o, double v) { o.alphas.alpha2 = v; }, n2.alphas.alpha2, r1.alphas.alpha2);
	addAmclParam(cmd, a, "--alpha3", "translation noise from translation", [](O& o, double v) { o.alphas.alpha3 = v; }, n2.alphas.alpha3, r1.alphas.alpha3);
	addAmclParam(cmd, a, "--alpha4", "translation noise from rotation", [](O& o, double v) { o.alphas.alpha4 = v; }, n2.alphas.alpha4, r1.alphas.alpha4);
	addAmclParam(cmd, a, "--max-beams", "max_beams (ROS 1: laser_max_beams)", [u](O& o, double v) { o.laser.maxBeams = u(v); }, n2.laser.maxBeams, r1.laser.maxBeams);
	addAmclParam(cmd, a, "--z-hit", "z_hit", [](O& o, double v) { o.laser.zHit = v; }, n2.laser.zHit, r1.laser.zHit);
	addAmclParam(cmd, a, "--z-rand", "z_rand", [](O& o, double v) { o.laser.zRand = v; }, n2.laser.zRand, r1.laser.zRand);
	addAmclParam(cmd, a, "--sigma-hit", "sigma_hit [m]", [](O& o, double v) { o.laser.sigmaHit = v; }, n2.laser.sigmaHit, r1.laser.sigmaHit);
	addAmclParam(cmd, a, "--laser-likelihood-max-dist", "laser_likelihood_max_dist [m]", [](O& o, double v) { o.laser.maxDist = v; }, n2.laser.maxDist, r1.laser.maxDist);
	addAmclParam(cmd, a, "--laser-min-range", "laser_min_range (< 0: the scan's) [m]", [](O& o, double v) { o.laser.laserMinRange = v; }, n2.laser.laserMinRange, r1.laser.laserMinRange);
	addAmclParam(cmd, a, "--laser-max-range", "laser_max_range (< 0: the scan's) [m]", [](O& o, double v) { o.laser.laserMaxRange = v; }, n2.laser.laserMaxRange, r1.laser.laserMaxRange);
	addAmclParam(cmd, a, "--update-min-d", "update_min_d [m]", [](O& o, double v) { o.updateMinD = v; }, n2.updateMinD, r1.updateMinD);
	addAmclParam(cmd, a, "--update-min-a", "update_min_a [rad]", [](O& o, double v) { o.updateMinA = v; }, n2.updateMinA, r1.updateMinA);
	addAmclParam(cmd, a, "--resample-interval", "resample_interval", [u](O& o, double v) { o.resampleInterval = u(v); }, n2.resampleInterval, r1.resampleInterval);
	addAmclParam(cmd, a, "--recovery-alpha-slow", "recovery_alpha_slow (0: off)", [](O& o, double v) { o.recoveryAlphaSlow = v; }, n2.recoveryAlphaSlow, r1.recoveryAlphaSlow);
	addAmclParam(cmd, a, "--recovery-alpha-fast", "recovery_alpha_fast (0: off)", [](O& o, double v) { o.recoveryAlphaFast = v; }, n2.recoveryAlphaFast, r1.recoveryAlphaFast);
}

void setupBaselineCommands(CLI::App& app)
{
	auto* base = app.add_subcommand("baseline", "comparison methods: degraded GPS alone, AMCL on an occupancy grid");
	base->require_subcommand(1);

	auto g = std::make_shared<GpsArgs>();
	auto* gps = base->add_subcommand("gps", "the degraded GPS fixes of a rawlog as a trajectory in the map frame");
	gps->add_option("--rawlog", g->rawlog, "rawlog (from spf import or spf simulate)")->required();
	gps->add_option("--map", g->map, "semantic wall map (or survey) giving the map frame");
	gps->add_option("--survey-config", g->surveyConfig, "survey configuration YAML for --map");
	gps->add_option("--origin", g->origin, "map frame origin lat,lon[,height] (instead of --map)");
	gps->add_option("--uere", g->uere, "sigma = HDOP x UERE for fixes without a stated sigma [m]")->capture_default_str();
	gps->add_option("-o,--output", g->out, "output directory (trajectory.tum, summary.json)")->required();
	gps->callback([g] { runGps(*g); });

	auto a = std::make_shared<AmclArgs>();
	auto* amcl = base->add_subcommand(
		"amcl", "nav2_amcl on an occupancy grid (diff odometry model, likelihood field, KLD, recovery), LiDAR + "
				"odometry; --gnss: AMCL + GNSS");
	amcl->add_option("--grid", a->grid, "grid directory from `spf gridmap build`")->required();
	amcl->add_option("--rawlog", a->rawlog, "rawlog to localise in")->required();
	amcl->add_option("-o,--output", a->out, "output directory (trajectory.tum, summary.json)")->required();
	amcl->add_option("--seed", a->opts.seed, "random seed")->capture_default_str();
	amcl->add_option("--defaults", a->defaults, "parameter defaults: nav2 (nav2_amcl) or ros1 (ROS 1 amcl)")
		->capture_default_str();
	amcl->add_flag("--gnss", a->opts.gnss, "AMCL + GNSS: weights times the likelihood of each update's GPS fix");
	amcl->add_flag("--init-gps", a->initGps, "start around a GPS fix with its stated sigma (default)");
	amcl->add_option(
			"--init-pose", a->pose,
			"start at a known pose x,y,yaw_deg[,sx,sy,syaw_deg] (map frame; default sigmas 0.5 m, 0.5 m, 15 deg)")
		->delimiter(',')
		->expected(3, 6);
	amcl->add_option("--init-box", a->box, "start uniformly in XMIN XMAX YMIN YMAX (map frame)")->expected(4);
	amcl->add_option("--init-yaw", a->initYaw, "known initial heading for --init-gps / --init-box [deg]");
	amcl->add_option("--init-yaw-sigma", a->opts.initYawSigmaDeg, "sigma of --init-yaw [deg]")->capture_default_str();
	amcl->add_option(
			"--gps-heading-distance", a->opts.gpsHeadingDistance,
			"GPS start without --init-yaw: start once the GPS track is this far from its first fix, with the "
			"chord's heading (0: first fix, uniform heading) [m]")
		->capture_default_str();
	amcl->add_option("--map", a->map, "semantic wall map (or survey) giving the map frame (GPS start, --gnss)");
	amcl->add_option("--survey-config", a->surveyConfig, "survey configuration YAML for --map");
	amcl->add_option("--origin", a->origin, "map frame origin lat,lon[,height]");
	amcl->add_option("--uere", a->opts.gpsUere, "sigma = HDOP x UERE for fixes without a stated sigma [m]")
		->capture_default_str();
	amcl->add_option(
			"--odom-rotation-scale", a->opts.odomRotationScale,
			"not amcl: multiply every odometry rotation by this calibrated factor (1: as recorded)")
		->capture_default_str();
	addAmclParams(amcl, *a);
	amcl->callback([a] { runAmclCommand(*a); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBaselineCommands)
