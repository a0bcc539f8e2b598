#include "asc_fish/core/episode/power_meter.h"

#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "asc_fish/core/util/format.h"

namespace asc_fish {
namespace {

double seconds(std::int64_t ns) { return 1e-9 * static_cast<double>(ns); }

}  // namespace

PowerMeter::PowerMeter(double timeout) : timeout_s_(timeout), timeout_ns_(static_cast<std::int64_t>(timeout * 1e9)) {
  if (!(timeout > 0.0) || !std::isfinite(timeout)) throw std::invalid_argument("power meter timeout must be > 0 s");
}

std::string PowerMeter::add(std::int64_t stamp, double voltage, double current) {
  std::string why;
  if (stamp <= 0) why = "it has no stamp (header.stamp 0): its time is unknown";
  else if (!std::isfinite(voltage)) why = format("its voltage is %f", voltage);
  else if (voltage < 0.0) why = format("its voltage %.3f V is negative", voltage);
  else if (!std::isfinite(current)) why = format("its current is %f", current);
  if (why.empty()) {
    samples_[stamp] = voltage * current;
  } else if (stamp > 0) {
    refused_[stamp] = why;
  }
  return why;
}

std::int64_t PowerMeter::newest() const {
  return samples_.empty() ? std::numeric_limits<std::int64_t>::min() : samples_.rbegin()->first;
}

double PowerMeter::powerAt(std::int64_t t) const {
  const auto after = samples_.lower_bound(t);
  if (after == samples_.end()) return samples_.rbegin()->second;
  if (after->first == t || after == samples_.begin()) return after->second;
  const auto before = std::prev(after);
  const double w = static_cast<double>(t - before->first) / static_cast<double>(after->first - before->first);
  return before->second + w * (after->second - before->second);
}

PowerMeter::Energy PowerMeter::energy(std::int64_t from, std::int64_t to) const {
  Energy e;
  if (to < from) {
    e.why = format("the interval [%.3f, %.3f] s ends before it starts", seconds(from), seconds(to));
    return e;
  }
  if (samples_.empty()) {
    e.why = "no sample yet";
    return e;
  }
  const auto bad = refused_.lower_bound(from);
  if (bad != refused_.end() && bad->first <= to) {
    e.why = format("the sample at %.3f s was refused: ", seconds(bad->first)) + bad->second;
    return e;
  }
  if (newest() < to - timeout_ns_) {
    e.why = format("stale: the newest sample (%.3f s) is %.3f s older than %.3f s (timeout %.3f s)", seconds(newest()),
                   seconds(to - newest()), seconds(to), timeout_s_);
    return e;
  }
  const std::int64_t oldest = samples_.begin()->first;
  if (oldest > from + timeout_ns_) {
    e.why = format("no sample within %.3f s before %.3f s (the oldest is at %.3f s)", timeout_s_, seconds(from),
                   seconds(oldest));
    return e;
  }
  // The neighbouring samples that bound a piece of [from, to] must be at most timeout apart.
  auto first = samples_.upper_bound(from);
  if (first != samples_.begin()) --first;
  auto last = samples_.lower_bound(to);
  if (last == samples_.end()) --last;
  for (auto it = first; it != last; ++it) {
    const auto next = std::next(it);
    if (next->first - it->first > timeout_ns_) {
      e.why = format("a gap of %.3f s between the samples at %.3f s and %.3f s (timeout %.3f s)",
                     seconds(next->first - it->first), seconds(it->first), seconds(next->first), timeout_s_);
      return e;
    }
  }
  // Trapezoids between the samples inside, with the power interpolated (or held) at both ends:
  // exact for the piecewise linear power the samples define.
  std::int64_t t = from;
  double p = powerAt(from);
  for (auto it = samples_.upper_bound(from); it != samples_.end() && it->first < to; ++it) {
    e.joules += 0.5 * (p + it->second) * seconds(it->first - t);
    t = it->first;
    p = it->second;
  }
  e.joules += 0.5 * (p + powerAt(to)) * seconds(to - t);
  e.known = true;
  return e;
}

void PowerMeter::forgetBefore(std::int64_t stamp) {
  auto keep = samples_.upper_bound(stamp);
  if (keep != samples_.begin()) --keep;
  samples_.erase(samples_.begin(), keep);
  refused_.erase(refused_.begin(), refused_.lower_bound(stamp));
}

void PowerMeter::clear() {
  samples_.clear();
  refused_.clear();
}

}  // namespace asc_fish
