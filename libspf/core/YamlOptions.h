#pragma once
// Loads any MRPT `CLoadableOptions` (whose loadFromConfigFile reads ini keys) from a YAML
// mapping, and rejects keys the options never read: a misspelt parameter is an error, not
// a silently kept default. A value that is a number but not a finite one (nan, .inf, 1e999)
// is refused for any key.

#include <mrpt/config/CLoadableOptions.h>

#include <string>

namespace YAML
{
class Node;
}

namespace spf
{
/** `section` must be a YAML mapping of scalars (or null/absent: nothing happens). `where`
 * names the file and section for error messages, e.g. "cfg/x.yaml: frontend.detector". */
void loadOptionsFromYaml(mrpt::config::CLoadableOptions& options, const YAML::Node& section, const std::string& where);
}  // namespace spf
