#include "asc_fish/core/sysid/synthetic_fish.h"

namespace asc_fish {

WorldParams hiddenFish(const WorldParams& nominal) {
  WorldParams p = nominal;
  // Order: blunt drag, slender drag, angular drag, Kutta lift, Magnus lift (zeros stay zero).
  const FluidCoefficients body_factor{1.25, 1.0, 0.85, 0.80, 1.0};
  const FluidCoefficients fin_factor{1.20, 0.80, 1.15, 1.30, 1.0};
  for (int i = 0; i < kNumFluidCoefficients; ++i) {
    p.body_fluid[i] *= body_factor[i];
    p.fin_fluid[i] *= fin_factor[i];
  }
  p.kp *= 0.875;
  return p;
}

std::vector<NamedGait> fitGaits() {
  NamedGait a{"hand gait (1.1 Hz)", handGait()};
  NamedGait b{"fast turning gait (1.6 Hz)", handGait()};
  b.gait.frequency_hz = 1.6;
  b.gait.phase_lag = 1.0;
  b.gait.amplitude << 0.15, 0.25, 0.35, 0.45;
  b.gait.offset << 0.04, 0.04, 0.04, 0.04;
  return {a, b};
}

NamedGait unseenGait() {
  NamedGait c{"unseen slow turning gait (0.8 Hz)", handGait()};
  c.gait.frequency_hz = 0.8;
  c.gait.phase_lag = 0.6;
  c.gait.amplitude << 0.25, 0.35, 0.45, 0.6;
  c.gait.offset << -0.03, -0.03, -0.03, -0.03;
  return c;
}

}  // namespace asc_fish
