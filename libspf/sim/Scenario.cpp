#include "libspf/sim/Scenario.h"

#include <filesystem>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
#include "libspf/io/CameraConfig.h"

namespace spf::sim
{
namespace
{
void readWorld(YamlSection y, WorldParams& w)
{
	y.getRange("trunk_diameter", w.trunkDiameterMin, w.trunkDiameterMax);
	y.getRange("post_diameter", w.postDiameterMin, w.postDiameterMax);
	y.getRange("trunk_height", w.trunkHeightMin, w.trunkHeightMax);
	y.getRange("post_height", w.postHeightMin, w.postHeightMax);
	w.missingVines = y.getDouble("missing_vines", w.missingVines);
	w.weedsPerM2 = y.getDouble("weeds_per_m2", w.weedsPerM2);
	y.getRange("weed_radius", w.weedRadiusMin, w.weedRadiusMax);
	y.getRange("weed_height", w.weedHeightMin, w.weedHeightMax);
	w.foliagePerM = y.getDouble("foliage_per_m", w.foliagePerM);
	w.foliageHalfWidth = y.getDouble("foliage_half_width", w.foliageHalfWidth);
	y.getRange("foliage_radius", w.foliageRadiusMin, w.foliageRadiusMax);
	y.getRange("foliage_z", w.foliageZMin, w.foliageZMax);
	w.headlandObjects = y.getInt("headland_objects", w.headlandObjects);
	y.getRange("headland_object_radius", w.headlandObjectRadiusMin, w.headlandObjectRadiusMax);
	y.getRange("headland_object_height", w.headlandObjectHeightMin, w.headlandObjectHeightMax);
	w.headlandDepth = y.getDouble("headland_depth", w.headlandDepth);
	w.pathClearance = y.getDouble("path_clearance", w.pathClearance);
	y.finish();
	if (w.trunkDiameterMin <= 0 || w.postDiameterMin <= 0 || w.weedRadiusMin <= 0 || w.foliageRadiusMin <= 0 ||
		w.headlandObjectRadiusMin <= 0)
		throw Error(y.where() + ": diameters and radii must be positive");
	if (w.missingVines < 0 || w.missingVines > 1) throw Error(y.where() + ": missing_vines must be in [0, 1]");
}

// A file named in the scenario, relative to the scenario file.
std::string besideScenario(const std::string& scenarioPath, const std::string& file)
{
	std::filesystem::path fp(file);
	if (fp.is_relative()) fp = std::filesystem::path(scenarioPath).parent_path() / fp;
	return fp.lexically_normal().string();
}

void readTrajectory(YamlSection y, TrajectoryParams& t, const std::string& scenarioPath)
{
	const std::string route = y.getString("route", "");
	if (!route.empty()) t.route = besideScenario(scenarioPath, route);
	t.corridors = y.getString("corridors", t.corridors);
	const std::string dir = y.getString("direction", t.reverse ? "reverse" : "forward");
	if (dir != "forward" && dir != "reverse")
		throw Error(y.where() + ": 'direction' must be 'forward' or 'reverse'");
	t.reverse = (dir == "reverse");
	t.speed = y.getDouble("speed", t.speed);
	t.turnSpeed = y.getDouble("turn_speed", t.turnSpeed);
	t.headlandExtension = y.getDouble("headland_extension", t.headlandExtension);
	t.startAt = y.getDouble("start_at", t.startAt);
	t.maxDuration = y.getDouble("max_duration", t.maxDuration);
	y.finish();
	if (!(t.speed > 0) || !(t.turnSpeed > 0)) throw Error(y.where() + ": speeds must be positive");
	if (t.headlandExtension < 0) throw Error(y.where() + ": headland_extension must be non-negative");
}

MotionEvent readEvent(YamlSection y)
{
	MotionEvent e;
	const std::string type = y.getString("type", "");
	e.at = y.getDouble("at", -1);
	if (e.at < 0) throw Error(y.where() + ": every event needs 'at' (seconds, >= 0)");
	if (type == "stop")
	{
		e.type = MotionEvent::Type::Stop;
		e.duration = y.getDouble("duration", 0);
		if (!(e.duration > 0)) throw Error(y.where() + ": a stop needs a positive 'duration'");
	}
	else if (type == "reverse")
	{
		e.type = MotionEvent::Type::Reverse;
		e.distance = y.getDouble("distance", 0);
		if (!(e.distance > 0)) throw Error(y.where() + ": a reverse needs a positive 'distance'");
	}
	else if (type == "kidnap")
	{
		e.type = MotionEvent::Type::Kidnap;
		if (y.has("to") == y.has("jump"))
			throw Error(y.where() + ": a kidnap needs exactly one of 'to' (path distance) or 'jump' (metres)");
		e.absolute = y.has("to");
		e.to = e.absolute ? y.getDouble("to", 0) : y.getDouble("jump", 0);
		y.getDouble(e.absolute ? "jump" : "to", 0);	 // mark the other key read (absent)
	}
	else
		throw Error(y.where() + ": unknown event type '" + type + "' (stop, reverse, kidnap)");
	y.finish();
	return e;
}

void readLidar(YamlSection y, LidarParams& l)
{
	l.beams = y.getInt("beams", l.beams);
	l.fovDeg = y.getDouble("fov_deg", l.fovDeg);
	l.minRange = y.getDouble("min_range", l.minRange);
	l.maxRange = y.getDouble("max_range", l.maxRange);
	l.rangeSigma = y.getDouble("range_sigma", l.rangeSigma);
	l.dropout = y.getDouble("dropout", l.dropout);
	l.x = y.getDouble("x", l.x);
	l.y = y.getDouble("y", l.y);
	l.z = y.getDouble("z", l.z);
	l.yawDeg = y.getDouble("yaw_deg", l.yawDeg);
	l.mountKnown = y.getBool("mount_known", l.mountKnown);
	y.finish();
}

void readCamera(YamlSection y, CameraParams& c)
{
	c.enabled = y.getBool("enabled", c.enabled);
	c.every = y.getInt("every", c.every);
	CameraIntrinsics pinhole{c.width, c.height, c.fx, c.fy, c.cx, c.cy, {0, 0, 0, 0, 0}};
	readPinholeIntrinsics(y, pinhole);
	c.width = pinhole.width, c.height = pinhole.height;
	c.fx = pinhole.fx, c.fy = pinhole.fy, c.cx = pinhole.cx, c.cy = pinhole.cy;
	c.x = y.getDouble("x", c.x);
	c.y = y.getDouble("y", c.y);
	c.z = y.getDouble("z", c.z);
	c.yawDeg = y.getDouble("yaw_deg", c.yawDeg);
	c.minDepth = y.getDouble("min_depth", c.minDepth);
	c.maxDepth = y.getDouble("max_depth", c.maxDepth);
	c.depthNoiseAt1m = y.getDouble("depth_noise_at_1m", c.depthNoiseAt1m);
	c.ground = y.getBool("ground", c.ground);
	YamlSection d = y.section("detection");
	c.missTrunk = d.getDouble("miss_trunk", c.missTrunk);
	c.missPole = d.getDouble("miss_pole", c.missPole);
	if (d.has("miss"))	// one rate for both classes
		c.missTrunk = c.missPole = d.getDouble("miss", 0);
	else
		d.getDouble("miss", 0);
	c.confusion = d.getDouble("confusion", c.confusion);
	c.falsePositives = d.getDouble("false_positives", c.falsePositives);
	c.maskMorphPx = d.getInt("mask_morph_px", c.maskMorphPx);
	c.minInstancePixels = d.getInt("min_instance_pixels", c.minInstancePixels);
	c.maxInstances = d.getInt("max_instances", c.maxInstances);
	d.finish();
	y.finish();
}

std::vector<GpsWindow> readWindows(YamlSection& y, const std::string& key, bool offsets)
{
	std::vector<GpsWindow> out;
	for (auto& w : y.list(key))
	{
		GpsWindow g;
		g.start = w.getDouble("start", 0);
		g.duration = w.getDouble("duration", -1);
		if (g.duration < 0) throw Error(w.where() + ": needs a non-negative 'duration'");
		if (offsets)
		{
			g.along = w.getDouble("along", 0);
			g.across = w.getDouble("across", 0);
		}
		w.finish();
		out.push_back(g);
	}
	return out;
}

void readGps(YamlSection y, GpsParams& g)
{
	g.enabled = y.getBool("enabled", g.enabled);
	g.model = y.getString("model", g.model);
	g.every = y.getInt("every", g.every);
	g.x = y.getDouble("x", g.x);
	g.y = y.getDouble("y", g.y);
	g.z = y.getDouble("z", g.z);
	g.fixQuality = y.getInt("fix_quality", g.fixQuality);
	g.outages = readWindows(y, "outages", false);
	g.offsets = readWindows(y, "offsets", true);
	y.finish();
	try
	{
		parseGpsNoiseSpec(g.model);
	}
	catch (const std::exception& e)
	{
		throw Error(y.where() + ": model: " + e.what());
	}
}

void readOdometry(YamlSection y, OdometryParams& o)
{
	o.scaleError = y.getDouble("scale_error", o.scaleError);
	o.slipSigma = y.getDouble("slip_sigma", o.slipSigma);
	o.lateralSlipSigma = y.getDouble("lateral_slip_sigma", o.lateralSlipSigma);
	o.headingDriftDegPerM = y.getDouble("heading_drift_deg_per_m", o.headingDriftDegPerM);
	o.headingNoiseDegPerSqrtM = y.getDouble("heading_noise_deg_per_sqrt_m", o.headingNoiseDegPerSqrtM);
	o.headingScaleError = y.getDouble("heading_scale_error", o.headingScaleError);
	o.turnNoiseDegPerSqrtRad = y.getDouble("turn_noise_deg_per_sqrt_rad", o.turnNoiseDegPerSqrtRad);
	y.finish();
	if (o.slipSigma < 0 || o.lateralSlipSigma < 0 || o.headingNoiseDegPerSqrtM < 0 || o.turnNoiseDegPerSqrtRad < 0)
		throw Error(y.where() + ": noise sigmas must be non-negative");
}

void readSurvey(YamlSection y, SurveyExportParams& s)
{
	s.noiseSigma = y.getDouble("noise_sigma", s.noiseSigma);
	s.removeFraction = y.getDouble("remove_fraction", s.removeFraction);
	s.removeMiddleOnly = y.getBool("remove_middle_only", s.removeMiddleOnly);
	y.finish();
	if (s.noiseSigma < 0) throw Error(y.where() + ": noise_sigma must be non-negative");
	if (s.removeFraction < 0 || s.removeFraction > 1) throw Error(y.where() + ": remove_fraction must be in [0, 1]");
}
}  // namespace

Scenario loadScenario(const std::string& path)
{
	Scenario sc;
	sc.path = path;
	YamlSection y = YamlSection::fromFile(path);
	sc.name = y.getString("name", std::filesystem::path(path).stem().string());
	const std::string layout = y.getString("layout", "");
	if (!layout.empty()) sc.layoutFile = besideScenario(path, layout);
	sc.frameRate = y.getDouble("frame_rate", sc.frameRate);
	if (!(sc.frameRate > 0)) throw Error(path + ": 'frame_rate' must be positive");
	sc.timeOrigin = y.getDouble("time_origin", sc.timeOrigin);
	if (!(sc.timeOrigin > 0)) throw Error(path + ": 'time_origin' must be positive (0 is MRPT's invalid timestamp)");
	readWorld(y.section("world"), sc.world);
	readTrajectory(y.section("trajectory"), sc.trajectory, path);
	for (auto& e : y.list("events")) sc.events.push_back(readEvent(e));
	if (!sc.trajectory.route.empty() && !sc.events.empty())
		throw Error(path + ": 'events' cannot be combined with trajectory.route (the route is driven as recorded)");
	readLidar(y.section("lidar"), sc.lidar);
	readCamera(y.section("camera"), sc.camera);
	readGps(y.section("gps"), sc.gps);
	readOdometry(y.section("odometry"), sc.odometry);
	readSurvey(y.section("survey"), sc.survey);
	YamlSection out = y.section("output");
	sc.output.dataset = out.getBool("dataset", sc.output.dataset);
	sc.output.rawlogCompression = out.getInt("rawlog_compression", sc.output.rawlogCompression);
	out.finish();
	if (sc.output.rawlogCompression < 0 || sc.output.rawlogCompression > 9)
		throw Error(path + ": output.rawlog_compression must be 0..9");
	y.finish();
	return sc;
}
}  // namespace spf::sim
