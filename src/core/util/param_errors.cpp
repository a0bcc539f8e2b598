#include "asc_fish/core/util/param_errors.h"

#include <algorithm>

namespace asc_fish {

void ParamErrors::add(const std::string& name, const std::string& message) {
  if (!has(name)) errors_.emplace_back(name, message);
}

bool ParamErrors::has(const std::string& name) const {
  return std::any_of(errors_.begin(), errors_.end(), [&](const auto& e) { return e.first == name; });
}

std::vector<std::string> ParamErrors::names() const {
  std::vector<std::string> out;
  for (const auto& e : errors_) out.push_back(e.first);
  return out;
}

std::string ParamErrors::message() const {
  if (errors_.size() == 1) return errors_.front().second;
  std::string out;
  for (const auto& e : errors_) out += (out.empty() ? "" : "; ") + e.second;
  return out.empty() ? out : std::to_string(errors_.size()) + " bad parameters: " + out;
}

}  // namespace asc_fish
