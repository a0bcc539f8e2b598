#pragma once
// Reading the package's YAML files (task, CPG parameters, training config, servo_mux config,
// randomisation): one way to load a file, to refuse keys a reader does not know and to name the file
// in a validation error. Each reader throws its own error type (TaskError, CpgParamError,
// std::invalid_argument), so it is a parameter.
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

namespace asc_fish {

// The file's YAML; a file that cannot be read or parsed throws Error("<path>: cannot read <what>: ...").
template <class Error>
YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": cannot read " + what + ": " + e.what());
  }
}

// Throws Error("<origin>: unknown key '<prefix><key>'") for the first key of the map not in `known`
// (a misspelt key would otherwise be a silent default).
template <class Error>
void refuseUnknownKeys(const YAML::Node& map, const std::set<std::string>& known, const std::string& origin,
                       const std::string& prefix = "") {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>("?");
    if (!known.count(key)) throw Error(origin + ": unknown key '" + prefix + key + "'");
  }
}

// The value read from a file, checked by its own validate(): its Error says where, "<origin>: <why>".
template <class Error, class Value>
void validateFrom(const Value& value, const std::string& origin) {
  try {
    value.validate();
  } catch (const Error& e) {
    throw Error(origin + ": " + e.what());
  }
}

}  // namespace asc_fish
