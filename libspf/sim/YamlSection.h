#pragma once
// Strict reading of a YAML mapping for the simulator's parameter files: every key read is
// recorded, and finish() rejects keys nobody read, so a typo in a scenario is an error that
// names the file and the key instead of a silently ignored setting.

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

namespace spf::sim
{
class YamlSection
{
   public:
	/** `where` names the file (and section) in error messages. An absent (null) node is an
	 * empty section: every value keeps its default. */
	YamlSection(YAML::Node node, std::string where);

	bool has(const std::string& key) const;
	double getDouble(const std::string& key, double def);
	int getInt(const std::string& key, int def);
	bool getBool(const std::string& key, bool def);
	std::string getString(const std::string& key, const std::string& def);
	/** [min, max] pair written as a two-element sequence; min <= max is checked. */
	void getRange(const std::string& key, double& lo, double& hi);
	/** A nested mapping. */
	YamlSection section(const std::string& key);
	/** A sequence of mappings (e.g. events); empty when absent. */
	std::vector<YamlSection> list(const std::string& key);

	/** Throws spf::Error for keys that were never read. */
	void finish() const;
	const std::string& where() const { return m_where; }

   private:
	/** Marks `key` read; false if absent or null. */
	bool fetch(const std::string& key, YAML::Node& out);
	YAML::Node m_node;
	std::string m_where;
	std::set<std::string> m_used;
};

/** Loads a YAML file, throwing spf::Error naming the file if it is missing or malformed. */
YAML::Node loadYamlFile(const std::string& path);
}  // namespace spf::sim
