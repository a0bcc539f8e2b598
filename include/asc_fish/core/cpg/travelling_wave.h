#pragma once
// The documented hand gait: a travelling wave down the body, the paper's "before optimisation" gait.
// joint i (0-based) follows  offset_i + amplitude_i * sin(2 pi f t - i * phase_lag).
// A positive phase_lag makes the wave travel from head to tail (the direction that gives thrust);
// a negative one makes it travel from tail to head.
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

struct TravellingWave {
  double frequency_hz = 1.1;
  double phase_lag = 0.8;  // rad between neighbouring joints
  JointVector amplitude = (JointVector() << 0.2, 0.3, 0.4, 0.5).finished();
  JointVector offset = JointVector::Zero();

  JointVector at(double t) const;
  // Throws std::invalid_argument naming the field when a value is non-finite or outside the joint limits.
  void validate() const;
};

// The hand gait every "before" figure is measured on (docs/model.md, "Calibration").
TravellingWave handGait();

}  // namespace asc_fish
