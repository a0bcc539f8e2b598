// Swims the fish on a travelling-wave gait in simulation and prints its speed and energy.
// usage: swim_gait --help.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/travelling_wave.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: swim_gait [--model PATH] [--seconds T] [--freq HZ] [--lag RAD] [--amp A1,A2,A3,A4] [--offset O1,O2,O3,O4]\n"
    "Swims the fish from rest on a travelling wave q_i = A_i sin(2 pi f t - i lag) + O_i and prints its\n"
    "speed and energy. Defaults: the hand gait (f 1.1 Hz, lag 0.8 rad, A 0.2,0.3,0.4,0.5 rad), 20 s.\n";

// --amp / --offset: one number per joint, head to tail.
void readJoints(const ToolArgs& args, const char* flag, const std::string& list, JointVector* out) {
  if (list.empty()) return;
  const std::vector<std::string> items = splitList(list);
  if (items.size() != static_cast<std::size_t>(kNumJoints)) args.fail(std::string(flag) + " needs 4 numbers, got '" + list + "'");
  for (int j = 0; j < kNumJoints; ++j) {
    if (!parseDouble(items[j], &(*out)[j])) args.fail(std::string(flag) + " needs 4 numbers, got '" + list + "'");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string model = defaultModelPath(), amp, offset;
  double seconds = 20.0;
  TravellingWave gait = handGait();
  ToolArgs args("swim_gait", kUsage);
  args.texts({{"--model", &model}, {"--amp", &amp}, {"--offset", &offset}});
  args.numbers({{"--seconds", &seconds, 0.02, 3600.0}, {"--freq", &gait.frequency_hz}, {"--lag", &gait.phase_lag}});
  args.parse(argc, argv);
  readJoints(args, "--amp", amp, &gait.amplitude);
  readJoints(args, "--offset", offset, &gait.offset);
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
