#include "asc_fish/core/util/launch_args.h"

#include <algorithm>
#include <regex>

namespace asc_fish {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Levenshtein distance, for the "did you mean" of a misspelt argument.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The <arg> tags of this file (comments and include arguments skipped): name and whole tag.
std::vector<std::pair<std::string, std::string>> argTags(const std::string& launch_xml) {
  static const std::regex comment("<!--[\\s\\S]*?-->");
  // <arg> inside <include> passes a value to the included file: not a declaration of this one.
  static const std::regex include("<include\\b[^>]*[^/]>[\\s\\S]*?</include>");
  static const std::regex arg("<arg\\s+[^>]*?\\bname\\s*=\\s*\"([^\"]+)\"[^>]*>");
  const std::string text = std::regex_replace(std::regex_replace(launch_xml, comment, ""), include, "");
  std::vector<std::pair<std::string, std::string>> tags;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), arg); it != std::sregex_iterator(); ++it) {
    tags.emplace_back((*it)[1], (*it)[0]);
  }
  return tags;
}

}  // namespace

std::vector<std::string> declaredLaunchArgs(const std::string& launch_xml) {
  std::vector<std::string> names;
  for (const auto& [name, tag] : argTags(launch_xml)) names.push_back(name);
  return names;
}

std::vector<std::string> settableLaunchArgs(const std::string& launch_xml) {
  static const std::regex value("\\svalue\\s*=");
  std::vector<std::string> names;
  for (const auto& [name, tag] : argTags(launch_xml)) {
    if (!std::regex_search(tag, value)) names.push_back(name);
  }
  return names;
}

LaunchCall parseLaunchCall(const std::vector<std::string>& argv, const std::string& launch_file_name) {
  LaunchCall call;
  for (const std::string& token : argv) {
    if (!call.found) {
      const auto slash = token.find_last_of('/');
      call.found = (slash == std::string::npos ? token : token.substr(slash + 1)) == launch_file_name;
      continue;
    }
    const auto eq = token.find(":=");
    if (eq == std::string::npos || eq == 0 || token[0] == '_') continue;  // options, private params, remaps
    call.names.push_back(token.substr(0, eq));
    call.values.push_back(token.substr(eq + 2));
  }
  return call;
}

std::vector<std::string> unknownLaunchArgs(const LaunchCall& call, const std::vector<std::string>& declared) {
  std::vector<std::string> unknown;
  for (const std::string& n : call.names) {
    if (!contains(declared, n)) unknown.push_back(n);
  }
  return unknown;
}

std::string launchCallRefusal(const LaunchCall& call, const std::string& name, const std::string& launch_xml,
                              const std::vector<std::string>& require_one_of, const std::string& reason) {
  if (!call.found) return "";
  const std::vector<std::string> declared = declaredLaunchArgs(launch_xml);
  const std::vector<std::string> unknown = unknownLaunchArgs(call, declared);
  if (!unknown.empty()) {
    std::string nearest;
    std::size_t best = 3;  // at most two letters wrong
    const std::vector<std::string> settable = settableLaunchArgs(launch_xml);
    for (const std::string& d : settable) {
      const std::size_t e = editDistance(unknown.front(), d);
      if (e < best) best = e, nearest = d;
    }
    return name + " has no argument '" + unknown.front() + "'" + (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") +
           "; roslaunch would ignore it. Its arguments: " + joined(settable);
  }
  if (!require_one_of.empty() &&
      std::none_of(require_one_of.begin(), require_one_of.end(), [&](const std::string& a) { return contains(call.names, a); })) {
    return name + ": " + (reason.empty() ? "" : reason + ": ") + "give one of " + joined(require_one_of) + " explicitly";
  }
  return "";
}

}  // namespace asc_fish
