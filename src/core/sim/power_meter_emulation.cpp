#include "asc_fish/core/sim/power_meter_emulation.h"

#include <cmath>
#include <stdexcept>

namespace asc_fish {

PowerMeterEmulation::PowerMeterEmulation(const Config& config)
    : config_(config), period_(1.0 / config.rate), rng_(config.seed) {
  if (!(config.rate > 0.0) || !std::isfinite(config.rate)) throw std::invalid_argument("rate must be > 0 Hz");
  if (!(config.voltage > 0.0) || !std::isfinite(config.voltage)) throw std::invalid_argument("voltage must be > 0 V");
  if (!(config.noise >= 0.0) || !std::isfinite(config.noise)) throw std::invalid_argument("noise must be >= 0 A");
}

void PowerMeterEmulation::advance(double time, double energy, std::vector<Sample>* out) {
  if (!started_) {
    started_ = true;
    start_ = last_time_ = time;
    last_energy_ = sample_energy_ = energy;
    return;
  }
  if (!(time > last_time_)) return;
  // A sample due within rounding of this step's time is this step's (1 ns: far below any rate).
  for (double t = start_ + static_cast<double>(next_k_) * period_; t <= time + 1e-9;
       t = start_ + static_cast<double>(++next_k_) * period_) {
    const double e = last_energy_ + (energy - last_energy_) * (t - last_time_) / (time - last_time_);
    const double power = (e - sample_energy_) / period_;
    sample_energy_ = e;
    const double noise = config_.noise > 0.0 ? config_.noise * rng_.normal() : 0.0;
    out->push_back(Sample{t, config_.voltage, power / config_.voltage + noise});
  }
  last_time_ = time;
  last_energy_ = energy;
}

}  // namespace asc_fish
