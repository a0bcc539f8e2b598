#pragma once
// PowerMeter: the servo rail's energy over an interval, from a power monitor's stamped samples
// (voltage and current, e.g. an INA219/INA226 publishing sensor_msgs/BatteryState). ROS-free (stamps
// in ns), so the trainer's and the compensator's per-tick energy is tested without a graph.
//
// - The rail power between two samples is interpolated linearly (the trapezoid of their powers),
//   by the samples' stamps, never their arrival: samples may arrive in any order.
// - Past the newest sample (or before the oldest) the power is held, up to `timeout`: a meter that
//   lags the tick a little still answers. Farther than that the meter is stale, and two neighbouring
//   samples more than `timeout` apart are a gap: then the energy is not known, and says why.
// - A refused sample (non-finite, negative voltage) is remembered at its stamp: an interval that
//   holds one is not known either, so a meter that sends garbage never reads as zero power.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace asc_fish {

class PowerMeter {
 public:
  // timeout: s, > 0; also the widest gap between two samples that is interpolated over.
  explicit PowerMeter(double timeout);

  // Empty when the sample is kept; otherwise why it is refused (it then marks its stamp bad).
  // current may be negative (a servo back-driven into the rail); voltage may not.
  std::string add(std::int64_t stamp, double voltage, double current);

  struct Energy {
    bool known = false;
    double joules = 0.0;  // when known
    std::string why;      // when not: no sample yet, stale, a gap, a refused sample
  };
  // The rail energy over [from, to] (ns, from <= to).
  Energy energy(std::int64_t from, std::int64_t to) const;

  bool empty() const { return samples_.empty(); }
  // The newest kept sample's stamp (empty(): INT64_MIN).
  std::int64_t newest() const;
  // Forgets samples and refusals no interval from `stamp` on needs (keeps the last one before it).
  void forgetBefore(std::int64_t stamp);
  void clear();
  double timeout() const { return timeout_s_; }
  std::size_t size() const { return samples_.size(); }

 private:
  double powerAt(std::int64_t t) const;  // samples_ not empty; holds past either end

  double timeout_s_;
  std::int64_t timeout_ns_;
  std::map<std::int64_t, double> samples_;       // stamp -> power (W)
  std::map<std::int64_t, std::string> refused_;  // stamp -> why
};

}  // namespace asc_fish
