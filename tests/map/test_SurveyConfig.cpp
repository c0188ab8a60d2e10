#include <catch2/catch.hpp>

#include <fstream>

#include "libspf/core/Error.h"
#include "libspf/map/SurveyConfig.h"
#include "tests/support/Errors.h"
#include "tests/support/TempPath.h"

using namespace spf;
using spf::test::contains;
using spf::test::errorOf;

namespace
{
std::string writeYaml(const std::string& name, const std::string& text)
{
	const std::string p = spf::test::scratchPath("test_map_") + name;
	std::ofstream(p) << text;
	return p;
}
}  // namespace

TEST_CASE("SurveyConfig: cfg/survey/riseholme.yaml spells out the defaults, and the measured row ends", "[map][config]")
{
	const SurveyConfig d;
	const SurveyConfig c = loadSurveyConfig(std::string(SPF_SOURCE_DIR) + "/cfg/survey/riseholme.yaml");
	CHECK(c.read.layer == d.read.layer);
	CHECK(c.read.nameAttribute == d.read.nameAttribute);
	CHECK(c.read.assumedCrs == d.read.assumedCrs);
	CHECK(c.read.csvXColumns == d.read.csvXColumns);
	CHECK(c.read.csvYColumns == d.read.csvYColumns);
	CHECK(c.read.csvGeometryColumns == d.read.csvGeometryColumns);
	CHECK(c.classAttribute == d.classAttribute);
	CHECK(c.classValues == d.classValues);
	CHECK(c.unknownClassPolicy == d.unknownClassPolicy);
	REQUIRE(c.rowRules.size() == d.rowRules.size());
	for (const auto& [k, r] : d.rowRules)
	{
		REQUIRE(c.rowRules.count(k));
		CHECK(c.rowRules.at(k).attribute == r.attribute);
		CHECK(c.rowRules.at(k).pattern == r.pattern);
	}
	CHECK(c.rowLines.row.attribute == d.rowLines.row.attribute);
	CHECK(c.rowLines.trunkSpacing == d.rowLines.trunkSpacing);
	CHECK(c.rowLines.postClearance == d.rowLines.postClearance);
	CHECK(c.duplicates.distance == d.duplicates.distance);
	CHECK(c.duplicates.policy == d.duplicates.policy);
	CHECK(c.offRow.distance == d.offRow.distance);
	CHECK(c.offRow.policy == d.offRow.policy);
	CHECK(c.minLandmarksPerRow == d.minLandmarksPerRow);
	CHECK(c.shortRowPolicy == d.shortRowPolicy);
	CHECK_FALSE(c.origin.has_value());
	// The one value that is not the default: the vineyard's end assemblies (docs/survey.md).
	CHECK(d.endAssemblyLength == 0.0);
	CHECK(c.endAssemblyLength == 0.8);
}

TEST_CASE("SurveyConfig: values are read, others keep their defaults", "[map][config]")
{
	const auto p = writeYaml(
		"custom.yaml",
		"classes:\n  attribute: kind\n  values: {T: trunk, P: post}\n  unknown: warn\n"
		"rows:\n  default: {attribute: row}\n"
		"row_lines:\n  trunk_spacing: 1.2\n"
		"validation:\n  off_row: {policy: warn}\n"
		"origin: {lat: 41.5, lon: -7.25, height: 120}\n");
	const SurveyConfig c = loadSurveyConfig(p);
	CHECK(c.classAttribute == "kind");
	CHECK(c.classValues.at("P") == LandmarkClass::Pole);
	CHECK(c.classValues.size() == 2);
	CHECK(c.unknownClassPolicy == CheckPolicy::Warn);
	CHECK(c.rowRules.size() == 1);
	CHECK(c.rowRules.at("default").attribute == "row");
	CHECK(c.rowLines.trunkSpacing == 1.2);
	CHECK(c.rowLines.postClearance == SurveyConfig{}.rowLines.postClearance);
	CHECK(c.offRow.policy == CheckPolicy::Warn);
	CHECK(c.offRow.distance == SurveyConfig{}.offRow.distance);
	REQUIRE(c.origin);
	CHECK(c.origin->lat_deg == 41.5);
	CHECK(c.origin->height_m == 120);
	SurveyConfig strict = c;
	strict.makeStrict();
	CHECK(strict.offRow.policy == CheckPolicy::Error);
	CHECK(strict.unknownClassPolicy == CheckPolicy::Error);
}

TEST_CASE("SurveyConfig: mistakes are errors naming the file and key", "[map][config][errors]")
{
	auto err = [](const std::string& name, const std::string& yaml) {
		const auto p = writeYaml(name, yaml);
		return std::make_pair(p, errorOf([&] { loadSurveyConfig(p); }));
	};
	{
		const auto [p, e] = err("typo.yaml", "validation:\n  duplicates: {distance: 0.2}\n");
		CHECK(contains(e, p + " [validation]: unknown key 'duplicates'"));
	}
	{
		const auto [p, e] = err("policy.yaml", "validation:\n  off_row: {policy: ignore}\n");
		CHECK(contains(e, p + " [validation] [off_row]: 'policy' must be 'warn' or 'error', got 'ignore'"));
	}
	{
		const auto [p, e] = err("regex.yaml", "rows:\n  vine: {attribute: r, pattern: '(unclosed'}\n");
		CHECK(contains(e, p + " [rows.vine]: 'pattern' is an invalid regular expression"));
	}
	{
		const auto [p, e] = err("class.yaml", "classes:\n  values: {vine: shrub}\n");
		CHECK(contains(e, p + " [classes]: 'values.vine' must be 'trunk' or 'pole', got 'shrub'"));
	}
	{
		const auto [p, e] = err("spacing.yaml", "row_lines:\n  trunk_spacing: -1\n");
		CHECK(contains(e, p + " [row_lines]: 'trunk_spacing' must be > 0"));
	}
	for (const char* v : {"-0.1", "6"})
	{
		const auto [p, e] = err("row_ends.yaml", std::string("row_ends:\n  assembly_length: ") + v + "\n");
		CHECK(contains(e, p + " [row_ends]: 'assembly_length' must be within [0, 5] m"));
	}
	for (const char* v : {".nan", ".inf"})
	{
		const auto [p, e] = err("row_ends.yaml", std::string("row_ends:\n  assembly_length: ") + v + "\n");
		CHECK(contains(e, p + " [row_ends]: 'assembly_length' must be finite"));
	}
	{
		const auto [p, e] = err("origin.yaml", "origin: {lat: 95, lon: 0}\n");
		CHECK(contains(e, p + " [origin]: 'lat' must be within [-90, 90]"));
	}
	{
		const auto [p, e] = err("bad.yaml", "classes: [unclosed\n");
		CHECK(contains(e, p + ": invalid YAML"));
	}
	{
		const auto [p, e] = err("camel.yaml", "idAttribute: name\n");
		CHECK(contains(e, p + ": unknown key 'idAttribute' (keys are snake_case: 'id_attribute')"));
	}
	{
		const auto [p, e] = err("type.yaml", "row_lines:\n  post_clearance: wide\n");
		CHECK(contains(e, p + " [row_lines]: 'post_clearance' must be a number"));
	}
	CHECK(contains(errorOf([] { loadSurveyConfig("/nonexistent/survey.yaml"); }), "/nonexistent/survey.yaml: configuration file not found"));
}

TEST_CASE("SurveyConfig: base: lays a file over another", "[map][config]")
{
	const auto base = writeYaml("base-survey.yaml", "id_attribute: label\nrow_lines:\n  trunk_spacing: 1.2\n  post_clearance: 0.5\n");
	const auto derived = writeYaml("derived-survey.yaml", "base: test_map_base-survey.yaml\nrow_lines:\n  trunk_spacing: 1.6\n");
	const SurveyConfig c = loadSurveyConfig(derived);
	CHECK(c.read.nameAttribute == "label");	// from the base
	CHECK(c.rowLines.trunkSpacing == 1.6);	// the derived file's
	CHECK(c.rowLines.postClearance == 0.5);	// the base's, in a section the derived file overrides
}
