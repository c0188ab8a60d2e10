#include "libspf/core/YamlSection.h"

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/config/CLoadableOptions.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "libspf/core/Error.h"
#include "libspf/core/YamlBase.h"

namespace spf
{
namespace
{
/** A mapping key as text: a key that is itself a list or mapping (YAML's "? " form) is an error,
 * not a yaml-cpp conversion exception. */
std::string unknownKey(const std::string& where, const std::string& key, const char* what)
{
	std::string msg = where + ": unknown " + what + " '" + key + "'";
	if (!isSnakeCase(key) && isSnakeCase(toSnakeCase(key)))
		msg += " (keys are snake_case: '" + toSnakeCase(key) + "')";
	return msg;
}

// An ini source that remembers which keys were asked for.
class CKeyRecordingConfig : public mrpt::config::CConfigFileBase
{
   public:
	mrpt::config::CConfigFileMemory values;
	mutable std::set<std::string> keysRead;

	void getAllSections(std::vector<std::string>& s) const override { values.getAllSections(s); }
	void getAllKeys(const std::string& section, std::vector<std::string>& keys) const override
	{
		values.getAllKeys(section, keys);
	}
	void clear() override { values.clear(); }

   protected:
	void writeString(const std::string& section, const std::string& name, const std::string& str) override
	{
		values.write(section, name, str);
	}
	std::string readString(
		const std::string& section, const std::string& name, const std::string& defaultStr,
		bool failIfNotFound) const override
	{
		keysRead.insert(name);
		return values.read_string(section, name, defaultStr, failIfNotFound);
	}
};
// n as a T; false (not yaml-cpp's exception) if it is not one.
template <typename T>
bool convert(const YAML::Node& n, T& out)
{
	try
	{
		out = n.as<T>();
		return true;
	}
	catch (const YAML::Exception&)
	{
		return false;
	}
}
}  // namespace

std::string keyText(const YAML::Node& key, const std::string& where)
{
	if (!key.IsScalar()) throw Error(where + ": a key must be plain text, not a list or mapping");
	return key.Scalar();
}

std::string toSnakeCase(const std::string& key)
{
	std::string out;
	for (const char c : key)
	{
		if (std::isupper(static_cast<unsigned char>(c)))
		{
			if (!out.empty() && out.back() != '_') out += '_';
			out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
		}
		else
			out += c;
	}
	return out;
}

bool isSnakeCase(const std::string& key)
{
	if (key.empty() || !std::islower(static_cast<unsigned char>(key[0]))) return false;
	for (const char c : key)
		if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
			return false;
	return true;
}

void loadOptionsFromYaml(mrpt::config::CLoadableOptions& options, const YAML::Node& section, const std::string& where)
{
	if (!section || section.IsNull()) return;
	if (!section.IsMap()) throw Error(where + ": must be a mapping of parameters");
	constexpr const char* kSection = "options";
	CKeyRecordingConfig cfg;
	std::vector<std::string> given;
	for (const auto& kv : section)
	{
		const auto key = keyText(kv.first, where);
		if (!kv.second.IsScalar()) throw Error(where + ": parameter '" + key + "' must be a single value");
		cfg.write(kSection, key, kv.second.as<std::string>());
		given.push_back(key);
	}
	try
	{
		options.loadFromConfigFile(cfg, kSection);
	}
	catch (const std::exception& e)
	{
		// Options name the ini section they were read from (here the internal one) and may start
		// with their component's name, which `where` already ends with.
		std::string what = e.what();
		const std::string internal = std::string(" (section [") + kSection + "])";
		if (const auto at = what.find(internal); at != std::string::npos) what.erase(at, internal.size());
		const auto last = where.rfind(": ");
		const std::string component = (last == std::string::npos ? where : where.substr(last + 2)) + ": ";
		if (what.rfind(component, 0) == 0) what.erase(0, component.size());
		throw Error(where + ": " + what);
	}
	for (const auto& key : given)
		if (!cfg.keysRead.count(key)) throw Error(unknownKey(where, key, "parameter"));
}

namespace
{
std::string trimmed(std::string s)
{
	const auto notSpace = [](unsigned char c) { return !std::isspace(c); };
	s.erase(s.begin(), std::find_if(s.begin(), s.end(), notSpace));
	s.erase(std::find_if(s.rbegin(), s.rend(), notSpace).base(), s.end());
	return s;
}
std::string lower(std::string s)
{
	std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
	return s;
}
// The key's text, trimmed; false when the section lacks the key.
bool readText(const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key,
	std::string& text)
{
	constexpr const char* kAbsent = "\x01";
	text = trimmed(source.read_string(section, key, kAbsent));
	return text != kAbsent;
}
}  // namespace

double readNumber(
	const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key, double current)
{
	std::string text;
	if (!readText(source, section, key, text)) return current;
	// Decimal only: strtod would also take hex ("0x10"), "nan" and "inf".
	const bool decimal = !text.empty() && lower(text).find('x') == std::string::npos &&
		std::all_of(text.begin(), text.end(), [](char c) {
			return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
		});
	char* end = nullptr;
	const double v = decimal ? std::strtod(text.c_str(), &end) : 0.0;
	if (!decimal || end != text.c_str() + text.size() || !std::isfinite(v))
		throw Error(key + ": not a finite number: '" + text + "'");
	return v;
}

int readInteger(
	const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key, int current)
{
	std::string text;
	if (!readText(source, section, key, text)) return current;
	const bool digits = !text.empty() &&
		std::all_of(text.begin() + (text[0] == '-' || text[0] == '+' ? 1 : 0), text.end(),
			[](char c) { return std::isdigit(static_cast<unsigned char>(c)); }) &&
		text.size() > (text[0] == '-' || text[0] == '+' ? 1u : 0u);
	errno = 0;
	char* end = nullptr;
	const long v = digits ? std::strtol(text.c_str(), &end, 10) : 0;
	if (!digits || errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
		throw Error(key + ": not an integer: '" + text + "'");
	return static_cast<int>(v);
}

bool readBoolean(
	const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key, bool current)
{
	std::string text;
	if (!readText(source, section, key, text)) return current;
	const std::string l = lower(text);
	if (l == "true" || l == "yes" || l == "on" || l == "1") return true;
	if (l == "false" || l == "no" || l == "off" || l == "0") return false;
	throw Error(key + ": not a boolean: '" + text + "'");
}

YamlSection::YamlSection(YAML::Node node, std::string where) : m_node(node), m_where(std::move(where))
{
	if (m_node && !m_node.IsNull() && !m_node.IsMap()) fail("expected a mapping of keys to values");
	// Looking a key up compares it with every key: a non-text key would throw from yaml-cpp there.
	if (m_node && m_node.IsMap())
		for (const auto& kv : m_node) keyText(kv.first, m_where);
}

YamlSection YamlSection::fromFile(const std::string& path) { return YamlSection(loadYamlWithBase(path), path); }

void YamlSection::fail(const std::string& what) const { throw Error(m_where + ": " + what); }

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
	if (!convert(n, v)) fail("'" + key + "' must be a number");
	if (!std::isfinite(v)) fail("'" + key + "' must be finite");
	return v;
}

int YamlSection::getInt(const std::string& key, int def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	int v = 0;
	if (!convert(n, v)) fail("'" + key + "' must be an integer");
	return v;
}

bool YamlSection::getBool(const std::string& key, bool def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	bool v = false;
	if (!convert(n, v)) fail("'" + key + "' must be true or false");
	return v;
}

std::string YamlSection::getString(const std::string& key, const std::string& def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	if (!n.IsScalar()) fail("'" + key + "' must be a string");
	return n.as<std::string>();
}

void YamlSection::getRange(const std::string& key, double& lo, double& hi)
{
	YAML::Node n;
	if (!fetch(key, n)) return;
	if (!n.IsSequence() || n.size() != 2) fail("'" + key + "' must be a [min, max] pair");
	try
	{
		lo = n[0].as<double>();
		hi = n[1].as<double>();
	}
	catch (const YAML::Exception&)
	{
		fail("'" + key + "' must be a [min, max] pair of numbers");
	}
	if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) fail("'" + key + "' needs finite min <= max");
}

std::vector<double> YamlSection::getNumbers(const std::string& key, std::size_t size, std::vector<double> def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	const std::string expected = size ? "a list of " + std::to_string(size) + " numbers" : "a list of numbers";
	if (!n.IsSequence() || (size && n.size() != size)) fail("'" + key + "' must be " + expected);
	std::vector<double> out;
	for (std::size_t i = 0; i < n.size(); ++i)
	{
		double v = 0;
		try
		{
			v = n[i].as<double>();
		}
		catch (const YAML::Exception&)
		{
			fail("'" + key + "' must be " + expected + " (item " + std::to_string(i + 1) + " is not)");
		}
		if (!std::isfinite(v)) fail("'" + key + "' item " + std::to_string(i + 1) + " must be finite");
		out.push_back(v);
	}
	return out;
}

std::vector<std::string> YamlSection::getStrings(const std::string& key, std::vector<std::string> def)
{
	YAML::Node n;
	if (!fetch(key, n)) return def;
	if (!n.IsSequence()) fail("'" + key + "' must be a list");
	std::vector<std::string> out;
	for (const auto& e : n)
	{
		if (!e.IsScalar()) fail("'" + key + "' must be a list of text values");
		out.push_back(e.as<std::string>());
	}
	return out;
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
	if (!n.IsSequence()) fail("'" + key + "' must be a list");
	for (std::size_t i = 0; i < n.size(); ++i)
		out.emplace_back(n[i], m_where + " [" + key + " #" + std::to_string(i + 1) + "]");
	return out;
}

std::vector<std::pair<std::string, std::string>> YamlSection::entries(const std::string& key)
{
	std::vector<std::pair<std::string, std::string>> out;
	YAML::Node n;
	if (!fetch(key, n)) return out;
	if (!n.IsMap()) fail("'" + key + "' must be a mapping");
	for (const auto& kv : n)
	{
		const auto k = keyText(kv.first, m_where);
		if (!kv.second.IsScalar()) fail("'" + key + "." + k + "' must be a single value");
		out.emplace_back(k, kv.second.as<std::string>());
	}
	return out;
}

YAML::Node YamlSection::node(const std::string& key)
{
	YAML::Node n;
	fetch(key, n);
	return n;
}

void YamlSection::options(const std::string& key, mrpt::config::CLoadableOptions& opts)
{
	YAML::Node n;
	if (!fetch(key, n)) return;
	loadOptionsFromYaml(opts, n, m_where + " [" + key + "]");
}

void YamlSection::finish() const
{
	if (!m_node || !m_node.IsMap()) return;
	for (const auto& kv : m_node)
	{
		const std::string key = keyText(kv.first, m_where);
		if (!m_used.count(key)) throw Error(unknownKey(m_where, key, "key"));
	}
}
}  // namespace spf
