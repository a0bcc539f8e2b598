#pragma once
// The median and range of a sample, as the project reports every distribution (over seeds, paths,
// targets or worlds): "median [min, max]".
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace asc_fish {

struct Spread {
  std::size_t n = 0;
  // NaN for an empty sample. The median of an even count is the mean of the middle two, so an
  // infinite one among them stays infinite (an energy per metre without progress is not hidden).
  double median = NAN, min = NAN, max = NAN;
};

Spread spreadOf(std::vector<double> values);

// "median [min, max]", each number printed with number_format; "-" for an empty sample.
std::string formatSpread(const Spread& s, const char* number_format = "%.3g");

}  // namespace asc_fish
