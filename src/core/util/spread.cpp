#include "asc_fish/core/util/spread.h"

#include <algorithm>
#include <cstdio>

namespace asc_fish {

Spread spreadOf(std::vector<double> values) {
  Spread s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

std::string formatSpread(const Spread& s, const char* number_format) {
  if (s.n == 0) return "-";
  const std::string f = std::string(number_format) + " [" + number_format + ", " + number_format + "]";
  char buf[128];
  std::snprintf(buf, sizeof buf, f.c_str(), s.median, s.min, s.max);
  return buf;
}

}  // namespace asc_fish
