#pragma once
// Configuration files that derive from another: a top-level `base: OTHER.yaml` (relative to
// the file that names it) loads OTHER first and lays this file's keys over it, mapping by
// mapping; a scalar or a sequence replaces the base's value, and `key: {}` keeps the base's
// section as it is. Used by the ablation configs (cfg/ablation/), so that each states only
// what it changes and follows its base when the base is retuned.

#include <yaml-cpp/yaml.h>

#include <string>

namespace spf
{
/** Loads `path` (a YAML mapping) and resolves its `base` chain; the result has no `base`
 * key. Throws spf::Error naming the file: not found, invalid YAML, not a mapping, a
 * non-string `base`, a cycle. */
YAML::Node loadYamlWithBase(const std::string& path);

/** `overlay` laid over `base` (deep for mappings, replacing otherwise); neither is modified. */
YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& overlay);
}  // namespace spf
