#include "libspf/sim/YamlSection.h"

#include <cmath>

#include "libspf/core/Error.h"

namespace spf::sim
{
YamlSection::YamlSection(YAML::Node node, std::string where) : m_node(node), m_where(std::move(where))
{
	if (m_node && !m_node.IsNull() && !m_node.IsMap())
		throw Error(m_where + ": expected a mapping of keys to values");
}

bool YamlSection::has(const std::string& key) const
{
	return m_node && m_node.IsMap() && m_node[key] && !m_node[key].IsNull();
}

bool YamlSection::fetch(const std::string& key, YAML::Node& out)
{
	m_used.insert(key);
	if (!has(key)) return false;
	out = m_node[key];
	return true;
}

double YamlSection::getDouble(const std::string& key, double def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	double v = 0;
	try
	{
		v = n.as<double>();
	}
	catch (const YAML::Exception&)
	{
		throw Error(m_where + ": '" + key + "' must be a number");
	}
	if (!std::isfinite(v)) throw Error(m_where + ": '" + key + "' must be finite");
	return v;
}

int YamlSection::getInt(const std::string& key, int def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	try
	{
		return n.as<int>();
	}
	catch (const YAML::Exception&)
	{
		throw Error(m_where + ": '" + key + "' must be an integer");
	}
}

bool YamlSection::getBool(const std::string& key, bool def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	try
	{
		return n.as<bool>();
	}
	catch (const YAML::Exception&)
	{
		throw Error(m_where + ": '" + key + "' must be true or false");
	}
}

std::string YamlSection::getString(const std::string& key, const std::string& def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	if (!n.IsScalar()) throw Error(m_where + ": '" + key + "' must be a string");
	return n.as<std::string>();
}

void YamlSection::getRange(const std::string& key, double& lo, double& hi)
{
	YAML::Node n;
	if (!fetch(key, n)) return;
	if (!n.IsSequence() || n.size() != 2)
		throw Error(m_where + ": '" + key + "' must be a [min, max] pair");
	try
	{
		lo = n[0].as<double>();
		hi = n[1].as<double>();
	}
	catch (const YAML::Exception&)
	{
		throw Error(m_where + ": '" + key + "' must be a [min, max] pair of numbers");
	}
	if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi))
		throw Error(m_where + ": '" + key + "' needs finite min <= max");
}

YamlSection YamlSection::section(const std::string& key)
{
	YAML::Node n;
	fetch(key, n);	// absent: an empty section
	return YamlSection(n, m_where + " [" + key + "]");
}

std::vector<YamlSection> YamlSection::list(const std::string& key)
{
	std::vector<YamlSection> out;
	YAML::Node n;
	if (!fetch(key, n)) return out;
	if (!n.IsSequence()) throw Error(m_where + ": '" + key + "' must be a list");
	for (std::size_t i = 0; i < n.size(); ++i)
		out.emplace_back(n[i], m_where + " [" + key + " #" + std::to_string(i + 1) + "]");
	return out;
}

void YamlSection::finish() const
{
	if (!m_node || !m_node.IsMap()) return;
	for (const auto& kv : m_node)
	{
		const std::string key = kv.first.as<std::string>();
		if (!m_used.count(key)) throw Error(m_where + ": unknown key '" + key + "'");
	}
}

YAML::Node loadYamlFile(const std::string& path)
{
	try
	{
		return YAML::LoadFile(path);
	}
	catch (const YAML::BadFile&)
	{
		throw Error(path + ": cannot read the file");
	}
	catch (const YAML::Exception& e)
	{
		throw Error(path + ": malformed YAML: " + e.what());
	}
}
}  // namespace spf::sim
