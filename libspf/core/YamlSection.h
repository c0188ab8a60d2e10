#pragma once
// The one reader of spf's configuration: YAML files (localiser and front-end configs,
// simulator scenarios and layouts, survey and camera configs) and the values of MRPT options
// structs (readNumber & co. below, for ini sections and YAML alike). Use it like this:
//
//     YamlSection cfg = YamlSection::fromFile(path);    // resolves `base:` (core/YamlBase.h)
//     double r = cfg.getDouble("max_range", 5.0);       // absent: the default
//     YamlSection lidar = cfg.section("lidar");         // a nested mapping
//     cfg.options("detector", detectorOptions);         // an MRPT CLoadableOptions sub-mapping
//     lidar.finish(); cfg.finish();                     // keys nobody read are errors
//
// Strict: every key read is recorded and finish() rejects the others, so a typo is an error
// naming the file, the section and the key instead of a silently kept default. Keys are
// snake_case; an unknown camelCase key is reported with its snake_case spelling. A value of
// the wrong type is an error (yaml-cpp's as<T>(fallback) would silently return the fallback).
// A mapping whose keys are data rather than option names (e.g. survey class values) is read
// with entries(). Errors are spf::Error: "<file> [section]: 'key' must be a number".

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace mrpt::config
{
class CConfigFileBase;
class CLoadableOptions;
}

namespace spf
{
class YamlSection
{
   public:
	/** `where` names the file (and section) in error messages. An absent (null) node is an
	 * empty section: every value keeps its default. Throws if the node is not a mapping. */
	YamlSection(YAML::Node node, std::string where);
	/** The file's top-level mapping, its `base:` chain resolved (an empty file: empty). */
	static YamlSection fromFile(const std::string& path);

	bool has(const std::string& key) const;
	double getDouble(const std::string& key, double def);
	int getInt(const std::string& key, int def);
	bool getBool(const std::string& key, bool def);
	std::string getString(const std::string& key, const std::string& def);
	/** [min, max] pair written as a two-element sequence; min <= max is checked. */
	void getRange(const std::string& key, double& lo, double& hi);
	/** A sequence of exactly `size` finite numbers (`size` 0: any length); absent: `def`. */
	std::vector<double> getNumbers(const std::string& key, std::size_t size, std::vector<double> def);
	/** A sequence of strings; absent: `def`. */
	std::vector<std::string> getStrings(const std::string& key, std::vector<std::string> def);
	/** A nested mapping (absent: an empty one). Call finish() on it. */
	YamlSection section(const std::string& key);
	/** A sequence of mappings (e.g. events); empty when absent. */
	std::vector<YamlSection> list(const std::string& key);
	/** A mapping of data keys (not option names, not checked for case) to scalars, in file
	 * order; absent: empty. */
	std::vector<std::pair<std::string, std::string>> entries(const std::string& key);
	/** The raw node of `key` (marked read), for values of several shapes; null if absent. */
	YAML::Node node(const std::string& key);
	/** Loads MRPT options from the sub-mapping `key` (ini keys = YAML keys, all scalars) and
	 * rejects the keys the options never read. Absent: the options are left as they are. */
	void options(const std::string& key, mrpt::config::CLoadableOptions& options);

	/** Throws spf::Error for keys that were never read. */
	void finish() const;
	const std::string& where() const { return m_where; }
	/** Throws spf::Error "<where>: <what>". */
	[[noreturn]] void fail(const std::string& what) const;

   private:
	/** Marks `key` read; false if absent or null. */
	bool fetch(const std::string& key, YAML::Node& out);
	YAML::Node m_node;
	std::string m_where;
	std::set<std::string> m_used;
};

/** Loads MRPT options from a YAML mapping of scalars (null/absent: nothing happens), rejecting
 * keys the options never read; `where` names file and section in errors. The values reach the
 * options' loadFromConfigFile as ini text, where the strict reads below check them. */
/** The text of a mapping key; a key that is a list or mapping (YAML's '? ' form) is an error
 * naming `where`. */
std::string keyText(const YAML::Node& key, const std::string& where);

void loadOptionsFromYaml(mrpt::config::CLoadableOptions& options, const YAML::Node& section, const std::string& where);

// Strict reads for T...Options::loadFromConfigFile, whether the section is an MRPT ini's (the
// stock app's [MetricMap]) or a YAML mapping (loadOptionsFromYaml): MRPT's read_double turns
// "x" into 0, read_int "3.5" into 3 and read_bool "perhaps" into false without a word. These
// refuse anything else, naming the key, and keep `current` when the key is absent.

/** A finite decimal number ("1e-3"; not "nan", "inf", hex). Throws spf::Error("KEY: not a
 * finite number: 'TEXT'"); range checks are the options' validate(). */
double readNumber(const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key,
	double current);
/** A whole number within int's range. Throws spf::Error("KEY: not an integer: 'TEXT'"). */
int readInteger(const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key,
	int current);
/** true/false, yes/no, on/off, 1/0. Throws spf::Error("KEY: not a boolean: 'TEXT'"). */
bool readBoolean(const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key,
	bool current);

/** "maxRange" -> "max_range". */
std::string toSnakeCase(const std::string& key);
/** True for lower-case letters, digits and '_', starting with a letter. */
bool isSnakeCase(const std::string& key);
}  // namespace spf
