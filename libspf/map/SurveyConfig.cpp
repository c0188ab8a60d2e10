#include "libspf/map/SurveyConfig.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <regex>
#include <set>

#include "libspf/core/Error.h"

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
/** Reads one YAML file with errors that name the file and the key path. */
class ConfigReader
{
   public:
	explicit ConfigReader(std::string path) : m_path(std::move(path)) {}

	[[noreturn]] void fail(const std::string& key, const std::string& why) const
	{
		throw Error(m_path + ": key '" + key + "': " + why);
	}

	void requireMap(const YAML::Node& n, const std::string& key, const std::set<std::string>& allowed) const
	{
		if (!n.IsMap()) fail(key, "expected a mapping");
		for (const auto& kv : n)
		{
			const auto k = kv.first.as<std::string>();
			if (!allowed.count(k))
			{
				std::string list;
				for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
				fail(key.empty() ? k : key + "." + k, "unknown key (expected one of: " + list + ")");
			}
		}
	}

	std::string str(const YAML::Node& n, const std::string& key) const
	{
		if (!n.IsScalar()) fail(key, "expected a text value");
		return n.as<std::string>();
	}

	double number(const YAML::Node& n, const std::string& key, double min) const
	{
		double v = 0;
		try
		{
			v = n.as<double>();
		}
		catch (const YAML::Exception&)
		{
			fail(key, "expected a number");
		}
		if (!std::isfinite(v) || v < min) fail(key, "must be a finite number >= " + std::to_string(min));
		return v;
	}

	std::vector<std::string> list(const YAML::Node& n, const std::string& key) const
	{
		if (!n.IsSequence()) fail(key, "expected a list");
		std::vector<std::string> out;
		for (const auto& e : n) out.push_back(str(e, key));
		return out;
	}

	CheckPolicy policy(const YAML::Node& n, const std::string& key) const
	{
		const std::string s = str(n, key);
		if (s == "warn") return CheckPolicy::Warn;
		if (s == "error") return CheckPolicy::Error;
		fail(key, "expected 'warn' or 'error', got '" + s + "'");
	}

	RowIdRule rowRule(const YAML::Node& n, const std::string& key) const
	{
		requireMap(n, key, {"attribute", "pattern"});
		RowIdRule r;
		if (!n["attribute"]) fail(key + ".attribute", "missing");
		r.attribute = str(n["attribute"], key + ".attribute");
		if (n["pattern"])
		{
			r.pattern = str(n["pattern"], key + ".pattern");
			try
			{
				std::regex check(r.pattern);
			}
			catch (const std::regex_error& e)
			{
				fail(key + ".pattern", std::string("invalid regular expression: ") + e.what());
			}
		}
		return r;
	}

	SurveyConfig::DistanceCheck distanceCheck(const YAML::Node& n, const std::string& key, SurveyConfig::DistanceCheck d) const
	{
		requireMap(n, key, {"distance", "policy"});
		if (n["distance"]) d.distance = number(n["distance"], key + ".distance", 0.0);
		if (n["policy"]) d.policy = policy(n["policy"], key + ".policy");
		return d;
	}

	void readAll(const YAML::Node& root, SurveyConfig& c) const
	{
		if (root.IsNull()) return;	// an empty file: all defaults
		requireMap(
			root, "", {"layer", "where", "other_geometries", "id_attribute", "assumed_crs", "csv", "classes", "rows",
					   "row_lines", "validation", "origin"});
		if (root["where"]) c.read.where = str(root["where"], "where");
		if (root["other_geometries"])
		{
			const std::string v = str(root["other_geometries"], "other_geometries");
			if (v != "skip" && v != "error") fail("other_geometries", "expected skip or error, got '" + v + "'");
			c.read.skipOtherGeometries = v == "skip";
		}
		if (root["layer"]) c.read.layer = str(root["layer"], "layer");
		if (root["id_attribute"]) c.read.nameAttribute = str(root["id_attribute"], "id_attribute");
		if (root["assumed_crs"]) c.read.assumedCrs = str(root["assumed_crs"], "assumed_crs");
		if (const auto csv = root["csv"])
		{
			requireMap(csv, "csv", {"x_columns", "y_columns", "geometry_columns"});
			if (csv["x_columns"]) c.read.csvXColumns = list(csv["x_columns"], "csv.x_columns");
			if (csv["y_columns"]) c.read.csvYColumns = list(csv["y_columns"], "csv.y_columns");
			if (csv["geometry_columns"]) c.read.csvGeometryColumns = list(csv["geometry_columns"], "csv.geometry_columns");
		}
		if (const auto cl = root["classes"]) readClasses(cl, c);
		if (const auto rows = root["rows"])
		{
			if (!rows.IsMap()) fail("rows", "expected a mapping of survey class value -> {attribute, pattern}");
			c.rowRules.clear();
			for (const auto& kv : rows)
			{
				const auto k = kv.first.as<std::string>();
				c.rowRules[k] = rowRule(kv.second, "rows." + k);
			}
		}
		if (const auto rl = root["row_lines"])
		{
			requireMap(rl, "row_lines", {"row", "trunk_spacing", "post_clearance"});
			if (rl["row"]) c.rowLines.row = rowRule(rl["row"], "row_lines.row");
			if (rl["trunk_spacing"]) c.rowLines.trunkSpacing = number(rl["trunk_spacing"], "row_lines.trunk_spacing", 0.0);
			if (c.rowLines.trunkSpacing <= 0) fail("row_lines.trunk_spacing", "must be > 0");
			if (rl["post_clearance"]) c.rowLines.postClearance = number(rl["post_clearance"], "row_lines.post_clearance", 0.0);
		}
		if (const auto v = root["validation"]) readValidation(v, c);
		if (const auto o = root["origin"]) readOrigin(o, c);
	}

	void readClasses(const YAML::Node& cl, SurveyConfig& c) const
	{
		requireMap(cl, "classes", {"attribute", "values", "unknown"});
		if (cl["attribute"]) c.classAttribute = str(cl["attribute"], "classes.attribute");
		if (const auto vals = cl["values"])
		{
			if (!vals.IsMap()) fail("classes.values", "expected a mapping of survey value -> trunk|pole");
			c.classValues.clear();
			for (const auto& kv : vals)
			{
				const auto k = kv.first.as<std::string>();
				const auto cls = parseClassName(str(kv.second, "classes.values." + k));
				if (!cls || *cls == LandmarkClass::Background)
					fail("classes.values." + k, "expected 'trunk' or 'pole'");
				c.classValues[k] = *cls;
			}
		}
		if (cl["unknown"]) c.unknownClassPolicy = policy(cl["unknown"], "classes.unknown");
	}

	void readValidation(const YAML::Node& v, SurveyConfig& c) const
	{
		requireMap(v, "validation", {"duplicate", "off_row", "short_row"});
		if (v["duplicate"]) c.duplicates = distanceCheck(v["duplicate"], "validation.duplicate", c.duplicates);
		if (v["off_row"]) c.offRow = distanceCheck(v["off_row"], "validation.off_row", c.offRow);
		if (const auto s = v["short_row"])
		{
			requireMap(s, "validation.short_row", {"min_landmarks", "policy"});
			if (s["min_landmarks"])
				c.minLandmarksPerRow = static_cast<int>(number(s["min_landmarks"], "validation.short_row.min_landmarks", 0.0));
			if (s["policy"]) c.shortRowPolicy = policy(s["policy"], "validation.short_row.policy");
		}
	}

	void readOrigin(const YAML::Node& o, SurveyConfig& c) const
	{
		if (o.IsScalar())
		{
			if (o.as<std::string>() != "centroid") fail("origin", "expected 'centroid' or {lat, lon, height}");
			c.origin.reset();
			return;
		}
		requireMap(o, "origin", {"lat", "lon", "height"});
		if (!o["lat"] || !o["lon"]) fail("origin", "needs lat and lon (degrees)");
		GeodeticPoint p;
		p.lat_deg = number(o["lat"], "origin.lat", -90.0);
		p.lon_deg = number(o["lon"], "origin.lon", -180.0);
		if (o["height"]) p.height_m = number(o["height"], "origin.height", -1e4);
		if (p.lat_deg > 90.0) fail("origin.lat", "must be within [-90, 90]");
		if (p.lon_deg > 180.0) fail("origin.lon", "must be within [-180, 180]");
		c.origin = p;
	}

   private:
	std::string m_path;
};
}  // namespace

SurveyConfig loadSurveyConfig(const std::string& yamlPath)
{
	YAML::Node root;
	try
	{
		root = YAML::LoadFile(yamlPath);
	}
	catch (const YAML::BadFile&)
	{
		throw Error(yamlPath + ": cannot read survey configuration");
	}
	catch (const YAML::Exception& e)
	{
		throw Error(yamlPath + ": invalid YAML: " + e.what());
	}
	SurveyConfig c;
	try
	{
		ConfigReader(yamlPath).readAll(root, c);
	}
	catch (const YAML::Exception& e)
	{
		throw Error(yamlPath + ": " + e.what());
	}
	return c;
}

}  // namespace spf
