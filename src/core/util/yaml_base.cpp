#include "asc_fish/core/util/yaml_base.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "asc_fish/core/util/yaml_file.h"

namespace asc_fish {
namespace fs = std::filesystem;
namespace {

// The folder of a file, "." for a bare name, so relative paths compare.
fs::path folderOf(const std::string& file) {
  const fs::path dir = fs::path(file).parent_path();
  return dir.empty() ? fs::path(".") : dir.lexically_normal();
}

}  // namespace

YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    merged[key] = merged[key] && merged[key].IsMap() && kv.second.IsMap() ? mergeYaml(merged[key], kv.second)
                                                                        : YAML::Clone(kv.second);
  }
  return merged;
}

YAML::Node loadYamlWithBase(const std::string& path, const std::string& what,
                            const std::function<void(const YAML::Node&, const std::string&)>& check,
                            const std::set<std::string>& path_keys) {
  // The chain, child first: each file's own keys (base removed, path keys rewritten relative to the
  // child's folder).
  const fs::path child_dir = folderOf(path);
  std::vector<YAML::Node> chain;
  std::vector<std::string> seen;  // the files read, as opened, for the cycle message
  std::set<fs::path> canonical;
  std::string file = path;
  std::string named_by;
  while (true) {
    if (!named_by.empty() && !fs::exists(file))
      throw std::invalid_argument(named_by + ": base '" + file + "' does not exist");
    const fs::path key = fs::weakly_canonical(fs::path(file));
    if (!canonical.insert(key).second) {
      std::string cycle;
      for (const std::string& s : seen) cycle += s + " -> ";
      throw std::invalid_argument(path + ": the base chain is a cycle: " + cycle + file);
    }
    seen.push_back(file);
    YAML::Node node = loadYamlFile<std::invalid_argument>(file, what);
    if (!node.IsMap()) {
      chain.push_back(node);
      break;
    }
    std::string base;
    if (const YAML::Node b = node["base"]) {
      if (!b.IsScalar() || b.as<std::string>().empty())
        throw std::invalid_argument(file + ": key 'base' must name a file");
      base = b.as<std::string>();
      node.remove("base");
    }
    if (check) check(node, file);
    const fs::path dir = folderOf(file);
    for (const std::string& k : path_keys) {
      if (file == path || !node[k] || !node[k].IsScalar()) continue;
      const std::string v = node[k].as<std::string>();
      if (v.empty() || fs::path(v).is_absolute()) continue;
      const fs::path rel = (dir / v).lexically_normal().lexically_relative(child_dir);
      node[k] = rel.empty() ? (dir / v).lexically_normal().string() : rel.string();
    }
    chain.push_back(node);
    if (base.empty()) break;
    named_by = file;
    file = fs::path(base).is_absolute() ? base : (dir / base).lexically_normal().string();
  }
  YAML::Node merged = chain.back();
  for (auto it = chain.rbegin() + 1; it != chain.rend(); ++it) merged = mergeYaml(merged, *it);
  return merged;
}

}  // namespace asc_fish
