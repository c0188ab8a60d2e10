#include "libspf/core/YamlOptions.h"

#include <mrpt/config/CConfigFileMemory.h>
#include <yaml-cpp/yaml.h>

#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"

namespace spf
{
namespace
{
constexpr const char* kSection = "options";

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
}  // namespace

void loadOptionsFromYaml(mrpt::config::CLoadableOptions& options, const YAML::Node& section, const std::string& where)
{
	if (!section || section.IsNull()) return;
	if (!section.IsMap()) throw Error(where + ": must be a mapping of parameters");
	CKeyRecordingConfig cfg;
	std::vector<std::string> given;
	for (const auto& kv : section)
	{
		const auto key = kv.first.as<std::string>();
		if (!kv.second.IsScalar()) throw Error(where + ": parameter '" + key + "' must be a single value");
		const auto value = kv.second.as<std::string>();
		// MRPT's readers take "nan", "inf" or "1e999" as numbers: no option has such a value.
		if (isNonFiniteNumber(value))
			throw Error(where + ": parameter '" + key + "': " + value + " is not a finite number");
		cfg.write(kSection, key, value);
		given.push_back(key);
	}
	try
	{
		options.loadFromConfigFile(cfg, kSection);
	}
	catch (const std::exception& e)
	{
		throw Error(where + ": " + e.what());
	}
	for (const auto& key : given)
		if (!cfg.keysRead.count(key)) throw Error(where + ": unknown parameter '" + key + "'");
}
}  // namespace spf
