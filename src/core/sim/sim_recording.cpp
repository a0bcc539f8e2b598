#include "asc_fish/core/sim/sim_recording.h"

#include <cmath>
#include <deque>
#include <stdexcept>

namespace asc_fish {

Recording simulateRecording(FishSim* sim, const TravellingWave& gait, double seconds, const std::string& name,
                            int delay_ticks, const Pose2D& start) {
  gait.validate();
  if (!(seconds > 0.0) || !std::isfinite(seconds)) throw std::invalid_argument("simulateRecording: seconds must be > 0");
  if (delay_ticks < 0) throw std::invalid_argument("simulateRecording: delay_ticks must be >= 0");
  const double period = sim->controlPeriod();
  const int ticks = static_cast<int>(std::lround(seconds / period));
  Recording rec;
  rec.name = name;
  sim->reset(start);
  // What the servos still have to act on: the safe pose (zero) until the first command arrives.
  std::deque<JointVector> in_flight(static_cast<std::size_t>(delay_ticks), JointVector::Zero());
  auto track = [&](double t) {
    const FishState s = sim->observe();
    rec.poses.push_back({t, s.pose});
    rec.joints.push_back({t, s.q});
  };
  track(0.0);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * period;
    const JointVector command = gait.at(t);
    rec.commands.push_back({t, command});
    in_flight.push_back(command);
    const JointVector acting = in_flight.front();
    in_flight.pop_front();
    const StepStatus status = sim->step(acting);
    if (!status.ok) throw std::runtime_error("simulateRecording '" + name + "': " + status.message);
    track((k + 1) * period);
  }
  return rec;
}

}  // namespace asc_fish
