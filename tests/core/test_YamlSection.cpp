#include <catch2/catch.hpp>

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/config/CLoadableOptions.h>

#include <fstream>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
#include "tests/support/TempPath.h"

using Catch::Contains;
using spf::YamlSection;

namespace
{
std::string writeYaml(const std::string& name, const std::string& text)
{
	const std::string path = spf::test::scratchPath("yamlsection_") + name;
	std::ofstream(path) << text;
	return path;
}

struct TToyOptions : public mrpt::config::CLoadableOptions
{
	double max_range = 5.0;
	int beams = 10;
	bool enabled = true;
	void loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s) override
	{
		max_range = spf::readNumber(c, s, "max_range", max_range);
		beams = spf::readInteger(c, s, "beams", beams);
		enabled = spf::readBoolean(c, s, "enabled", enabled);
	}
};
}  // namespace

TEST_CASE("YamlSection: every file may derive from another with base:", "[core]")
{
	writeYaml("base.yaml", "rate: 2\nlidar: {beams: 100, range: 30}\n");
	const std::string derived = writeYaml("derived.yaml", "base: yamlsection_base.yaml\nlidar: {beams: 50}\n");
	YamlSection y = YamlSection::fromFile(derived);
	CHECK(y.getInt("rate", 0) == 2);
	YamlSection lidar = y.section("lidar");
	CHECK(lidar.getInt("beams", 0) == 50);
	CHECK(lidar.getDouble("range", 0) == 30.0);
	CHECK(lidar.getDouble("noise", 0.25) == 0.25);	// absent: the default
	CHECK_NOTHROW(lidar.finish());
	CHECK_NOTHROW(y.finish());
	// An empty file is an empty configuration.
	YamlSection empty = YamlSection::fromFile(writeYaml("empty.yaml", ""));
	CHECK(empty.getInt("rate", 7) == 7);
}

TEST_CASE("YamlSection: unknown keys, camelCase keys and wrong types are errors naming file and key", "[core]")
{
	const std::string path = writeYaml("bad.yaml", "lidar: {maxRange: 4, beams: many}\nrate: 2\n");
	YamlSection y = YamlSection::fromFile(path);
	YamlSection lidar = y.section("lidar");
	CHECK_THROWS_WITH(lidar.getInt("beams", 0), Contains(path + " [lidar]: 'beams' must be an integer"));
	CHECK_THROWS_WITH(lidar.finish(), Contains("unknown key 'maxRange' (keys are snake_case: 'max_range')"));
	CHECK_THROWS_WITH(y.finish(), Contains(path + ": unknown key 'rate'"));
	CHECK_THROWS_AS(YamlSection::fromFile(path + ".missing"), spf::Error);
}

TEST_CASE("YamlSection: MRPT options from a sub-mapping, unknown parameters rejected", "[core]")
{
	const std::string path = writeYaml("opts.yaml", "good: {max_range: 3.5}\nbad: {max_range: 3, maxBeams: 4}\n");
	YamlSection y = YamlSection::fromFile(path);
	TToyOptions o;
	y.options("good", o);
	CHECK(o.max_range == 3.5);
	CHECK(o.beams == 10);
	y.options("absent", o);	 // nothing happens
	CHECK(o.max_range == 3.5);
	CHECK_THROWS_WITH(y.options("bad", o), Contains("unknown parameter 'maxBeams' (keys are snake_case: 'max_beams')"));
	CHECK(spf::toSnakeCase("breakpointLambdaDeg") == "breakpoint_lambda_deg");
	CHECK(spf::isSnakeCase("max_range"));
	CHECK_FALSE(spf::isSnakeCase("maxRange"));
}

TEST_CASE("Strict option values: the same checks from an ini section and from YAML", "[core]")
{
	// MRPT's own readers would take "abc" as 0, "3.5" as 3 and "perhaps" as false.
	const std::vector<std::pair<std::string, std::string>> bad = {{"max_range", "abc"}, {"max_range", "nan"},
		{"max_range", "inf"}, {"max_range", "0x10"}, {"max_range", "1e999"}, {"beams", "3.5"}, {"beams", "ten"},
		{"beams", "99999999999"}, {"beams", "-"}, {"enabled", "perhaps"}};
	for (const auto& [key, value] : bad)
	{
		INFO(key << " = " << value);
		TToyOptions ini;
		const mrpt::config::CConfigFileMemory text("[s]\n" + key + " = " + value + "\n");
		CHECK_THROWS_WITH(ini.loadFromConfigFile(text, "s"), Contains(key + ": not a"));
		const std::string path = writeYaml("strict.yaml", "opts: {" + key + ": '" + value + "'}\n");
		TToyOptions yaml;
		CHECK_THROWS_WITH(YamlSection::fromFile(path).options("opts", yaml), Contains(path + " [opts]: " + key + ": not a"));
	}
	TToyOptions o;
	o.loadFromConfigFile(mrpt::config::CConfigFileMemory("[s]\nmax_range = -2.5e-1\nbeams = +7\nenabled = off\n"), "s");
	CHECK(o.max_range == -0.25);
	CHECK(o.beams == 7);
	CHECK_FALSE(o.enabled);
	o.loadFromConfigFile(mrpt::config::CConfigFileMemory("[s]\n"), "s");	// absent keys: unchanged
	CHECK(o.max_range == -0.25);
	CHECK(o.beams == 7);
}
