// `spf baseline gps|amcl`: the comparison methods, run by our own tools on the same rawlogs as
// the localiser. See docs/evaluation.md.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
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
	std::ofstream out(path);
	out << j.dump(2) << "\n";
	if (!out) throw spf::Error(path + ": cannot write");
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
struct AmclArgs
{
	std::string grid, rawlog, map, surveyConfig, origin, out;
	spf::AmclOptions opts;
	bool initGps = false;
	std::vector<double> box;
	double initYaw = std::nan("");
};

void amclProgress(std::size_t done, std::size_t total)
{
	std::fprintf(stderr, "\r  amcl: frame %zu / %zu", done, total);
	if (done == total) std::fprintf(stderr, "\n");
}

void runAmclCommand(AmclArgs a)
{
	spf::GridInfo info;
	auto grid = spf::loadGridDirectory(a.grid, &info);
	if (!a.box.empty())
	{
		if (a.initGps) throw spf::Error("baseline amcl: --init-gps and --init-box exclude each other");
		if (a.box.size() != 4) throw spf::Error("baseline amcl: --init-box takes XMIN XMAX YMIN YMAX");
		a.opts.init = spf::AmclOptions::Init::Box;
		a.opts.boxX0 = a.box[0];
		a.opts.boxX1 = a.box[1];
		a.opts.boxY0 = a.box[2];
		a.opts.boxY1 = a.box[3];
	}
	else
	{
		a.opts.init = spf::AmclOptions::Init::Gps;
		a.opts.origin = spf::cli::originFrom(a.origin, a.map, a.surveyConfig);
		if (!a.opts.origin) a.opts.origin = info.origin;
		if (!a.opts.origin)
			throw spf::Error(
				"baseline amcl: GPS initialisation needs the map frame: --map, --origin, or a grid built with one");
	}
	if (!std::isnan(a.initYaw)) a.opts.initYawDeg = a.initYaw;

	const auto frames = readFrames(a.rawlog);
	const auto r = spf::runAmcl(grid, frames, a.opts, &amclProgress);
	std::fprintf(stderr, "\n");
	makeOutputDir(a.out);
	const std::string tum = a.out + "/trajectory.tum";
	spf::writeTum(tum, r.trajectory, {"spf baseline amcl on " + a.rawlog + " with grid " + a.grid + ", seed " + std::to_string(a.opts.seed)});
	const auto& o = a.opts;
	nlohmann::json j = {
		{"method", "amcl"},
		{"rawlog", a.rawlog},
		{"grid", a.grid},
		{"grid_source_rawlog", info.sourceRawlog},
		{"seed", o.seed},
		{"frames", r.frames},
		{"poses", r.trajectory.size()},
		{"updates", r.updates},
		{"particles", {{"min", r.minParticles}, {"max", r.maxParticles}, {"mean", r.meanParticles}}},
		{"seconds", r.seconds},
		{"init",
		 {{"mode", o.init == spf::AmclOptions::Init::Gps ? "gps" : "box"},
		  {"stamp", r.initStamp},
		  {"x", r.initX},
		  {"y", r.initY},
		  {"sigma_m", r.initSigma}}},
		{"parameters",
		 {{"min_particles", o.minParticles},
		  {"max_particles", o.maxParticles},
		  {"kld_err", o.kldEpsilon},
		  {"kld_delta", o.kldDelta},
		  {"kld_bin_xy_m", o.kldBinXY},
		  {"kld_bin_phi_deg", o.kldBinPhiDeg},
		  {"laser_max_beams", o.maxBeams},
		  {"laser_sigma_hit", o.sigmaHit},
		  {"laser_z_hit", o.zHit},
		  {"laser_z_rand", o.zRandom},
		  {"laser_likelihood_max_dist", o.likelihoodMaxDist},
		  {"odom_alpha", {o.alpha1, o.alpha2, o.alpha3, o.alpha4}},
		  {"update_min_d", o.updateMinD},
		  {"update_min_a", o.updateMinA}}}};
	if (r.initYawDeg)
	{
		j["init"]["yaw_deg"] = *r.initYawDeg;
		j["init"]["yaw_sigma_deg"] = *r.initYawSigmaDeg;
		j["init"]["yaw_source"] = o.initYawDeg ? "--init-yaw" : "GPS track chord";
	}
	j["parameters"]["gps_heading_distance_m"] = o.gpsHeadingDistance;
	if (o.init == spf::AmclOptions::Init::Box) j["init"]["box"] = {o.boxX0, o.boxX1, o.boxY0, o.boxY1};
	writeJson(a.out + "/summary.json", j);
	std::printf(
		"AMCL baseline: %zu poses, %zu filter updates, particles %zu..%zu (mean %.0f), %.2f s\n"
		"written: %s, %s/summary.json\n",
		r.trajectory.size(), r.updates, r.minParticles, r.maxParticles, r.meanParticles, r.seconds, tum.c_str(),
		a.out.c_str());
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
		"amcl", "MRPT Monte Carlo localisation on an occupancy grid (likelihood field, KLD), LiDAR + odometry only");
	amcl->add_option("--grid", a->grid, "grid directory from `spf gridmap build`")->required();
	amcl->add_option("--rawlog", a->rawlog, "rawlog to localise in")->required();
	amcl->add_option("-o,--output", a->out, "output directory (trajectory.tum, summary.json)")->required();
	amcl->add_option("--seed", a->opts.seed, "random seed")->capture_default_str();
	amcl->add_flag("--init-gps", a->initGps, "initialise around the first GPS fix with its stated sigma (default)");
	amcl->add_option("--init-box", a->box, "initialise uniformly in XMIN XMAX YMIN YMAX (map frame)")->expected(4);
	amcl->add_option("--init-yaw", a->initYaw, "known initial heading [deg] (default: unknown, uniform)");
	amcl->add_option("--init-yaw-sigma", a->opts.initYawSigmaDeg, "sigma of --init-yaw [deg]")->capture_default_str();
	amcl->add_option(
			"--gps-heading-distance", a->opts.gpsHeadingDistance,
			"GPS init without --init-yaw: start once the GPS track is this far from its first fix, with the "
			"chord's heading (0: first fix, uniform heading) [m]")
		->capture_default_str();
	amcl->add_option("--map", a->map, "semantic wall map (or survey) giving the map frame (for GPS initialisation)");
	amcl->add_option("--survey-config", a->surveyConfig, "survey configuration YAML for --map");
	amcl->add_option("--origin", a->origin, "map frame origin lat,lon[,height]");
	amcl->add_option("--uere", a->opts.gpsUere, "sigma = HDOP x UERE for fixes without a stated sigma [m]")
		->capture_default_str();
	amcl->add_option("--min-particles", a->opts.minParticles, "KLD minimum")->capture_default_str();
	amcl->add_option("--max-particles", a->opts.maxParticles, "KLD maximum")->capture_default_str();
	amcl->add_option("--max-beams", a->opts.maxBeams, "beams used per scan")->capture_default_str();
	amcl->add_option("--sigma-hit", a->opts.sigmaHit, "likelihood field sigma [m]")->capture_default_str();
	amcl->add_option("--update-min-d", a->opts.updateMinD, "update after this translation [m]")->capture_default_str();
	amcl->add_option("--update-min-a", a->opts.updateMinA, "update after this rotation [rad]")->capture_default_str();
	amcl->callback([a] { runAmclCommand(*a); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupBaselineCommands)
