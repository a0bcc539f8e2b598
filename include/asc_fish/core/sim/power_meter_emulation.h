#pragma once
// PowerMeterEmulation: a power meter on the simulated fish's servo rail, so that energy_source power
// runs whole in simulation. The simulator tells it its cumulative servo energy after every step; it
// samples at its own rate, each sample's current the rail power averaged over the sample period
// divided by the rail voltage, plus Gaussian noise. Between the simulator's steps (a control period)
// the energy is interpolated linearly: the emulation sees no power variation inside a step.
//
// What it meters is the simulator's mechanical servo power, P = sum |tau dq|; a real rail also carries
// the servos' electrical losses and idle current (docs/power_meter.md). ROS-free.
#include <cstdint>
#include <vector>

#include "asc_fish/core/util/random.h"

namespace asc_fish {

class PowerMeterEmulation {
 public:
  struct Config {
    double rate = 100.0;    // Hz, > 0
    double voltage = 6.0;   // V, > 0: the rail's, constant
    double noise = 0.0;     // A, >= 0: the std of the current's noise
    std::uint64_t seed = 1;
  };
  struct Sample {
    double time = 0.0;  // s, of the end of its sample period
    double voltage = 0.0, current = 0.0;
  };

  explicit PowerMeterEmulation(const Config& config);  // throws std::invalid_argument on a bad field

  // The simulator is at `time` (s, increasing) having spent `energy` (J, cumulative, over resets
  // too). Appends the samples whose time has come since the last call. The first call only starts.
  void advance(double time, double energy, std::vector<Sample>* out);

 private:
  Config config_;
  double period_;
  Rng rng_;
  bool started_ = false;
  double start_ = 0.0;          // the time of the first call: samples at start_ + k period
  std::int64_t next_k_ = 1;
  double last_time_ = 0.0, last_energy_ = 0.0;  // of the last call
  double sample_energy_ = 0.0;  // at the last sample
};

}  // namespace asc_fish
