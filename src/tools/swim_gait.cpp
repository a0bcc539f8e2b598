// Swims the fish on a travelling-wave gait in simulation and prints its speed and energy.
// usage: swim_gait [--model PATH] [--seconds T] [--freq HZ] [--lag RAD] [--amp A1,A2,A3,A4] [--offset O1,..,O4]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/travelling_wave.h"

using namespace asc_fish;

int main(int argc, char** argv) {
  std::string model = defaultModelPath();
  double seconds = 20.0;
  TravellingWave gait = handGait();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "swim_gait: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--model") model = next();
    else if (a == "--seconds") seconds = std::stod(next());
    else if (a == "--freq") gait.frequency_hz = std::stod(next());
    else if (a == "--lag") gait.phase_lag = std::stod(next());
    else if (a == "--amp" || a == "--offset") {
      JointVector& v = a == "--amp" ? gait.amplitude : gait.offset;
      std::stringstream ss(next());
      std::string item;
      for (int j = 0; j < kNumJoints && std::getline(ss, item, ','); ++j) v[j] = std::stod(item);
    } else {
      std::cerr << "usage: swim_gait [--model PATH] [--seconds T] [--freq HZ] [--lag RAD] [--amp A1,A2,A3,A4] [--offset O1,O2,O3,O4]\n";
      return 2;
    }
  }
  try {
    gait.validate();
    FishSim sim(model);
    const int steps = static_cast<int>(std::lround(seconds / sim.controlPeriod()));
    double x_half = 0.0, t_half = 0.0;
    for (int k = 0; k < steps; ++k) {
      const StepStatus st = sim.step(gait.at(sim.time()));
      if (!st.ok) {
        std::cerr << "swim_gait: simulation diverged at t=" << sim.time() << ": " << st.message << "\n";
        return 1;
      }
      if (k == steps / 2) {
        x_half = sim.observe().pose.x;
        t_half = sim.time();
      }
    }
    const FishState s = sim.observe();
    const double steady_speed = (s.pose.x - x_half) / (s.time - t_half);
    std::printf("gait: f=%.3f Hz lag=%.3f rad amp=[%.3f %.3f %.3f %.3f]\n", gait.frequency_hz, gait.phase_lag,
                gait.amplitude[0], gait.amplitude[1], gait.amplitude[2], gait.amplitude[3]);
    std::printf("after %.1f s: x=%.3f m y=%.3f m yaw=%.3f rad\n", s.time, s.pose.x, s.pose.y, s.pose.yaw);
    std::printf("mean speed %.4f m/s (second half %.4f m/s), energy %.3f J, %.3f J/m\n", s.pose.x / s.time,
                steady_speed, s.energy, s.energy / std::max(1e-9, std::abs(s.pose.x)));
  } catch (const std::exception& e) {
    std::cerr << "swim_gait: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
