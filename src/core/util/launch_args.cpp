#include "asc_fish/core/util/launch_args.h"

#include <algorithm>
#include <regex>

namespace asc_fish {

std::vector<std::string> declaredLaunchArgs(const std::string& launch_xml) {
  static const std::regex comment("<!--[\\s\\S]*?-->");
  // <arg> inside <include> passes a value to the included file: not a declaration of this one.
  static const std::regex include("<include\\b[^>]*[^/]>[\\s\\S]*?</include>");
  static const std::regex arg("<arg\\s+[^>]*?\\bname\\s*=\\s*\"([^\"]+)\"");
  const std::string text = std::regex_replace(std::regex_replace(launch_xml, comment, ""), include, "");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), arg); it != std::sregex_iterator(); ++it) {
    names.push_back((*it)[1]);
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
    if (std::find(declared.begin(), declared.end(), n) == declared.end()) unknown.push_back(n);
  }
  return unknown;
}

}  // namespace asc_fish
