#include "libspf/map/SurveyConfig.h"

#include <yaml-cpp/yaml.h>

#include <regex>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"

namespace spf
{
void SurveyConfig::makeStrict()
{
	unknownClassPolicy = CheckPolicy::Error;
	duplicates.policy = CheckPolicy::Error;
	offRow.policy = CheckPolicy::Error;
	shortRowPolicy = CheckPolicy::Error;
}

std::string_view policyName(CheckPolicy p) { return p == CheckPolicy::Warn ? "warn" : "error"; }

namespace
{
CheckPolicy readPolicy(YamlSection& y, const std::string& key, CheckPolicy current)
{
	const std::string s = y.getString(key, std::string(policyName(current)));
	if (s == "warn") return CheckPolicy::Warn;
	if (s == "error") return CheckPolicy::Error;
	y.fail("'" + key + "' must be 'warn' or 'error', got '" + s + "'");
}

double readAtLeast(YamlSection& y, const std::string& key, double current, double min)
{
	const double v = y.getDouble(key, current);
	if (v < min) y.fail("'" + key + "' must be >= " + std::to_string(min));
	return v;
}

RowIdRule readRowRule(YamlSection y)
{
	RowIdRule r;
	if (!y.has("attribute")) y.fail("'attribute' is missing");
	r.attribute = y.getString("attribute", "");
	r.pattern = y.getString("pattern", "");
	if (!r.pattern.empty())
		try
		{
			std::regex check(r.pattern);
		}
		catch (const std::regex_error& e)
		{
			y.fail(std::string("'pattern' is an invalid regular expression: ") + e.what());
		}
	y.finish();
	return r;
}

SurveyConfig::DistanceCheck readDistanceCheck(YamlSection y, SurveyConfig::DistanceCheck d)
{
	d.distance = readAtLeast(y, "distance", d.distance, 0.0);
	d.policy = readPolicy(y, "policy", d.policy);
	y.finish();
	return d;
}

void readClasses(YamlSection cl, SurveyConfig& c)
{
	c.classAttribute = cl.getString("attribute", c.classAttribute);
	const bool given = cl.has("values");
	const auto values = cl.entries("values");  // survey value -> trunk|pole
	if (given) c.classValues.clear();
	for (const auto& [value, name] : values)
	{
		const auto cls = parseClassName(name);
		if (!cls || *cls == LandmarkClass::Background)
			cl.fail("'values." + value + "' must be 'trunk' or 'pole', got '" + name + "'");
		c.classValues[value] = *cls;
	}
	c.unknownClassPolicy = readPolicy(cl, "unknown", c.unknownClassPolicy);
	cl.finish();
}

void readRows(YamlSection& root, SurveyConfig& c)
{
	const YAML::Node rows = root.node("rows");	// survey class value -> {attribute, pattern}
	if (!rows || rows.IsNull()) return;
	if (!rows.IsMap()) root.fail("'rows' must be a mapping of survey class value -> {attribute, pattern}");
	c.rowRules.clear();
	for (const auto& kv : rows)
	{
		const auto value = kv.first.as<std::string>();
		c.rowRules[value] = readRowRule(YamlSection(kv.second, root.where() + " [rows." + value + "]"));
	}
}

void readRowLines(YamlSection rl, SurveyConfig& c)
{
	if (rl.has("row")) c.rowLines.row = readRowRule(rl.section("row"));
	c.rowLines.trunkSpacing = rl.getDouble("trunk_spacing", c.rowLines.trunkSpacing);
	if (c.rowLines.trunkSpacing <= 0) rl.fail("'trunk_spacing' must be > 0");
	c.rowLines.postClearance = readAtLeast(rl, "post_clearance", c.rowLines.postClearance, 0.0);
	rl.finish();
}

void readRowEnds(YamlSection re, SurveyConfig& c)
{
	c.endAssemblyLength = re.getDouble("assembly_length", c.endAssemblyLength);
	// Anchor assemblies reach one to two metres beyond the end post; more is a unit mistake.
	if (!(c.endAssemblyLength >= 0.0 && c.endAssemblyLength <= 5.0)) re.fail("'assembly_length' must be within [0, 5] m");
	re.finish();
}

void readValidation(YamlSection v, SurveyConfig& c)
{
	c.duplicates = readDistanceCheck(v.section("duplicate"), c.duplicates);
	c.offRow = readDistanceCheck(v.section("off_row"), c.offRow);
	YamlSection shortRow = v.section("short_row");
	c.minLandmarksPerRow = shortRow.getInt("min_landmarks", c.minLandmarksPerRow);
	if (c.minLandmarksPerRow < 0) shortRow.fail("'min_landmarks' must be >= 0");
	c.shortRowPolicy = readPolicy(shortRow, "policy", c.shortRowPolicy);
	shortRow.finish();
	v.finish();
}

void readOrigin(YamlSection& root, SurveyConfig& c)
{
	const YAML::Node o = root.node("origin");
	if (!o || o.IsNull()) return;
	if (o.IsScalar())
	{
		if (o.as<std::string>() != "centroid") root.fail("'origin' must be 'centroid' or {lat, lon, height}");
		c.origin.reset();
		return;
	}
	YamlSection y(o, root.where() + " [origin]");
	if (!y.has("lat") || !y.has("lon")) y.fail("needs lat and lon (degrees)");
	GeodeticPoint p;
	p.lat_deg = y.getDouble("lat", 0);
	p.lon_deg = y.getDouble("lon", 0);
	p.height_m = y.getDouble("height", p.height_m);
	if (p.lat_deg < -90.0 || p.lat_deg > 90.0) y.fail("'lat' must be within [-90, 90]");
	if (p.lon_deg < -180.0 || p.lon_deg > 180.0) y.fail("'lon' must be within [-180, 180]");
	if (p.height_m < -1e4) y.fail("'height' must be >= -10000 m");
	y.finish();
	c.origin = p;
}
}  // namespace

namespace
{
SurveyConfig readSurveyConfig(const std::string& yamlPath)
{
	YamlSection root = YamlSection::fromFile(yamlPath);
	SurveyConfig c;
	c.read.where = root.getString("where", c.read.where);
	const std::string other = root.getString("other_geometries", c.read.skipOtherGeometries ? "skip" : "error");
	if (other != "skip" && other != "error") root.fail("'other_geometries' must be skip or error, got '" + other + "'");
	c.read.skipOtherGeometries = other == "skip";
	c.read.layer = root.getString("layer", c.read.layer);
	c.read.nameAttribute = root.getString("id_attribute", c.read.nameAttribute);
	c.read.assumedCrs = root.getString("assumed_crs", c.read.assumedCrs);
	{
		YamlSection csv = root.section("csv");
		c.read.csvXColumns = csv.getStrings("x_columns", c.read.csvXColumns);
		c.read.csvYColumns = csv.getStrings("y_columns", c.read.csvYColumns);
		c.read.csvGeometryColumns = csv.getStrings("geometry_columns", c.read.csvGeometryColumns);
		csv.finish();
	}
	readClasses(root.section("classes"), c);
	readRows(root, c);
	readRowLines(root.section("row_lines"), c);
	readRowEnds(root.section("row_ends"), c);
	readValidation(root.section("validation"), c);
	readOrigin(root, c);
	root.finish();
	return c;
}
}  // namespace

SurveyConfig loadSurveyConfig(const std::string& yamlPath)
{
	try
	{
		return readSurveyConfig(yamlPath);
	}
	catch (const YAML::Exception& e)  // e.g. a key that is not text
	{
		throw Error(yamlPath + ": " + e.what());
	}
}

}  // namespace spf
