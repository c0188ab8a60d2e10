// Localiser configurations: every option reader of the filter and the likelihood sections.
#include <yaml-cpp/yaml.h>

#include "FuzzSupport.h"
#include "libspf/localization/Localizer.h"

SPF_FUZZ_TARGET(localizer_config)
{
	const std::string text(reinterpret_cast<const char*>(data), size);
	YAML::Node root;
	try
	{
		root = YAML::Load(text);
	}
	catch (const YAML::Exception&)
	{
		return 0;  // not YAML: the file loader reports that (loadYamlWithBase)
	}
	return spf::fuzz::expectOnlySpfErrors([&] {
		if (!root.IsMap()) return;
		spf::TLocalizerConfig config;
		config.loadFromYaml(root, "fuzz.yaml");	// the likelihood section too
	});
}
