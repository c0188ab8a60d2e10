#include "libspf/core/YamlBase.h"

#include <filesystem>
#include <vector>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"

namespace spf
{
YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& overlay)
{
	if (!base.IsMap() || !overlay.IsMap()) return YAML::Clone(overlay);
	YAML::Node out = YAML::Clone(base);
	const YAML::Node& lookup = out;  // const operator[]: looking a key up must not add it
	for (const auto& kv : overlay)
	{
		const std::string key = kv.first.as<std::string>();
		const YAML::Node mine = lookup[key];
		out[key] = mine ? mergeYaml(mine, kv.second) : YAML::Clone(kv.second);
	}
	return out;
}

namespace
{
YAML::Node loadChain(const std::filesystem::path& path, std::vector<std::filesystem::path>& chain)
{
	const std::string name = path.string();
	if (!isRegularFile(path)) throw Error(name + ": configuration file not found");
	std::error_code ec;  // a path the system cannot resolve is compared as written
	auto canonical = std::filesystem::weakly_canonical(path, ec);
	if (ec) canonical = path;
	for (const auto& p : chain)
		if (p == canonical) throw Error(name + ": 'base' chain returns to this file (cycle)");
	chain.push_back(canonical);
	YAML::Node node;
	try
	{
		node = YAML::LoadFile(name);
	}
	catch (const YAML::Exception& e)
	{
		throw Error(name + ": invalid YAML: " + e.what());
	}
	if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);  // an empty file: all defaults
	if (!node.IsMap()) throw Error(name + ": configuration must be a YAML mapping");
	for (const auto& kv : node) keyText(kv.first, name);  // the merge below needs text keys
	const YAML::Node baseKey = node["base"];
	if (!baseKey) return node;
	if (!baseKey.IsScalar() || baseKey.Scalar().empty())
		throw Error(name + ": 'base' must be the path of another configuration file");
	std::filesystem::path basePath = baseKey.Scalar();
	if (basePath.is_relative()) basePath = path.parent_path() / basePath;
	node.remove("base");
	return mergeYaml(loadChain(basePath, chain), node);
}
}  // namespace

YAML::Node loadYamlWithBase(const std::string& path)
{
	std::vector<std::filesystem::path> chain;
	return loadChain(path, chain);
}
}  // namespace spf
