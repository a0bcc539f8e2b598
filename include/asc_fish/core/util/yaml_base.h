#pragma once
// A YAML file that names the file it changes: `base: FILE` (relative to its own folder) and only the
// keys that differ. loadYamlWithBase reads the chain and merges it, the child over its base: nested
// maps key by key, anything else (a scalar, a list) replaced whole. So an experiment's config is a
// few lines over the config it varies, and the merged result is validated as one file would be.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>

namespace asc_fish {

// The merged YAML of `path` and its chain of bases, without the `base` key. `check(node, file)` is
// called on every file of the chain (without its `base` key) before merging, so a reader can refuse
// an unknown key naming the file that holds it. `path_keys` are top-level keys whose value is a
// file path relative to the folder of the file that says it: a value inherited from a base is
// rewritten relative to `path`'s folder, so it names the same file. Throws std::invalid_argument
// naming the file: one that cannot be read, a base that is not a string, a missing base (with the
// file that names it), a cycle (with the chain).
YAML::Node loadYamlWithBase(const std::string& path, const std::string& what,
                            const std::function<void(const YAML::Node&, const std::string&)>& check = {},
                            const std::set<std::string>& path_keys = {});

// `over` merged onto a copy of `base`: maps key by key (recursively), anything else replaced.
YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& over);

}  // namespace asc_fish
