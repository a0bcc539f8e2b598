#include "asc_fish/core/util/tool_args.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace asc_fish {
namespace {

// " >= 1", " in [0, 10]" or "": the bounds a refusal names, only those that were asked for.
std::string boundsText(bool has_lo, bool has_hi, const std::string& lo, const std::string& hi) {
  if (has_lo && has_hi) return " in [" + lo + ", " + hi + "]";
  if (has_lo) return " >= " + lo;
  if (has_hi) return " <= " + hi;
  return "";
}

std::string shortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A refusal on the way through argv, turned into the message and status by parse().
struct Refusal {
  std::string why;
};

template <typename Flag>
const Flag* find(const std::vector<Flag>& flags, const std::string& name) {
  for (const Flag& f : flags) {
    if (name == f.flag) return &f;
  }
  return nullptr;
}

}  // namespace

bool parseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && errno == 0 && std::isfinite(*v);
}

bool parseLong(const std::string& s, long* v) {
  char* end = nullptr;
  errno = 0;
  *v = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && *end == '\0' && errno == 0;
}

ToolArgs::ToolArgs(std::string tool, std::string usage) : tool_(std::move(tool)), usage_(std::move(usage)) {}

void ToolArgs::texts(std::initializer_list<Text> flags) { texts_.insert(texts_.end(), flags); }
void ToolArgs::integers(std::initializer_list<Integer> flags) { integers_.insert(integers_.end(), flags); }
void ToolArgs::numbers(std::initializer_list<Number> flags) { numbers_.insert(numbers_.end(), flags); }
void ToolArgs::ranges(std::initializer_list<Range> flags) { ranges_.insert(ranges_.end(), flags); }
void ToolArgs::switches(std::initializer_list<Switch> flags) { switches_.insert(switches_.end(), flags); }
void ToolArgs::lists(std::initializer_list<List> flags) { lists_.insert(lists_.end(), flags); }

void ToolArgs::parse(int argc, const char* const* argv) const {
  const int status = parse(argc, argv, std::cout, std::cerr);
  if (status >= 0) std::exit(status);
}

int ToolArgs::parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) const {
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        out << usage_;
        return 0;
      }
      if (skip_ros_remappings_ && flag.rfind("__", 0) == 0 && flag.find(":=") != std::string::npos) continue;
      if (const Switch* s = find(switches_, flag)) {
        *s->out = true;
        continue;
      }
      if (positionals_ && flag.rfind("-", 0) != 0) {
        positionals_->push_back(flag);
        continue;
      }
      if (!find(texts_, flag) && !find(integers_, flag) && !find(numbers_, flag) && !find(ranges_, flag) &&
          !find(lists_, flag)) {
        throw Refusal{"unknown argument '" + flag + "'"};
      }
      if (i + 1 >= argc) throw Refusal{flag + " needs a value"};
      parseOne(flag, argv[++i]);
    }
  } catch (const Refusal& r) {
    return fail(r.why, err);
  }
  return -1;
}

void ToolArgs::parseOne(const std::string& flag, const std::string& v) const {
  if (const Text* t = find(texts_, flag)) {
    *t->out = v;
  } else if (const List* l = find(lists_, flag)) {
    l->out->push_back(v);
  } else if (const Integer* n = find(integers_, flag)) {
    long x = 0;
    if (!parseLong(v, &x) || x < n->lo || x > n->hi) {
      throw Refusal{flag + " needs a whole number" +
           boundsText(n->lo != std::numeric_limits<long>::min(), n->hi != std::numeric_limits<long>::max(),
                      std::to_string(n->lo), std::to_string(n->hi)) +
           ", got '" + v + "'"};
    }
    *n->out = x;
  } else if (const Number* d = find(numbers_, flag)) {
    double x = 0.0;
    if (!parseDouble(v, &x) || x < d->lo || x > d->hi) {
      throw Refusal{flag + " needs a number" +
                    boundsText(std::isfinite(d->lo), std::isfinite(d->hi), shortNumber(d->lo), shortNumber(d->hi)) +
                    ", got '" + v + "'"};
    }
    *d->out = x;
  } else if (const Range* r = find(ranges_, flag)) {
    const std::size_t comma = v.find(',');
    std::pair<double, double> x;
    if (comma == std::string::npos || !parseDouble(v.substr(0, comma), &x.first) ||
        !parseDouble(v.substr(comma + 1), &x.second) || x.first > x.second) {
      throw Refusal{flag + " needs two numbers MIN,MAX (MIN <= MAX), got '" + v + "'"};
    }
    *r->out = x;
  }
}

std::vector<std::string> splitList(const std::string& comma_separated) {
  std::vector<std::string> out;
  std::stringstream ss(comma_separated);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void ToolArgs::fail(const std::string& why) const { std::exit(fail(why, std::cerr)); }

int ToolArgs::fail(const std::string& why, std::ostream& err) const {
  err << tool_ << ": " << why << "\n" << usage_;
  return 2;
}

}  // namespace asc_fish
