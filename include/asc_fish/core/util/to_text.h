#pragma once
// A value as the refusals and messages print it: operator<< with the stream's defaults (6
// significant digits, "inf", "nan"); a vector as "[a, b, c]". One form for every config's
// "<field> = <value> is invalid" message, in the core and in the nodes.
#include <sstream>
#include <string>
#include <vector>

namespace asc_fish {

template <typename T>
std::string toText(const T& v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// With `precision` significant digits: where close values must be told apart (a file that is read
// back, a range's bounds).
inline std::string toText(double v, int precision) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

template <typename T>
std::string toText(const std::vector<T>& v) {
  std::ostringstream o;
  o << "[";
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
  o << "]";
  return o.str();
}

}  // namespace asc_fish
