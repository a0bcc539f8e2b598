#pragma once
// printf-style text for the messages that name a time or a count with a fixed number of digits
// ("tick at 1.020 s"), where toText's 6 significant digits would print 1.02 and 12.3456 alike.
#include <cstdio>
#include <string>

namespace asc_fish {

template <class... Numbers>
std::string format(const char* fmt, Numbers... numbers) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, numbers...);
  return buf;
}

}  // namespace asc_fish
