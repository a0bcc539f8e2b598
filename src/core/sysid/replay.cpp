#include "asc_fish/core/sysid/replay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {

SimTrajectory replay(FishSim* sim, const Recording& rec, int delay_ticks) {
  if (delay_ticks < 0) throw std::invalid_argument("replay: delay_ticks must be >= 0, got " + std::to_string(delay_ticks));
  if (rec.commands.empty() || rec.poses.empty()) {
    throw RecordingError("recording '" + rec.name + "' has no commands or no poses to replay");
  }
  const double period = sim->controlPeriod();
  const double t0 = std::max(rec.commands.front().t, rec.poses.front().t);
  const double t_end = std::min(rec.commands.back().t + period, rec.poses.back().t);
  // Stamps of a 50 Hz driver jitter by microseconds: a command belongs to the tick it is within
  // a small fraction of a period of.
  const double slack = 1e-3 * period;
  const int ticks = static_cast<int>(std::floor((t_end - t0) / period + 1e-9));
  sim->reset(poseAt(rec.poses, t0));
  SimTrajectory out;
  out.t.reserve(ticks + 1);
  out.pose.reserve(ticks + 1);
  auto record = [&](double t) {
    const FishState s = sim->observe();
    out.t.push_back(t);
    out.pose.push_back(s.pose);
    out.q.push_back(s.q);
  };
  record(t0);
  std::size_t next = 0;  // first command not yet in effect at the acting tick
  for (int k = 0; k < ticks; ++k) {
    // The servo acts now on what was sent delay_ticks ticks ago.
    const double sent_by = t0 + (k - delay_ticks) * period + slack;
    while (next < rec.commands.size() && rec.commands[next].t <= sent_by) ++next;
    const JointVector command = next == 0 ? JointVector::Zero() : rec.commands[next - 1].q;
    const StepStatus status = sim->step(command);
    record(t0 + (k + 1) * period);
    if (!status.ok) {
      out.ok = false;
      out.message = status.message;
      break;
    }
  }
  return out;
}

Pose2D poseAt(const SimTrajectory& traj, double t) {
  if (traj.t.empty()) throw std::invalid_argument("poseAt: empty simulated trajectory");
  if (t <= traj.t.front()) return traj.pose.front();
  if (t >= traj.t.back()) return traj.pose.back();
  const auto it = std::upper_bound(traj.t.begin(), traj.t.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - traj.t.begin());
  const double w = (t - traj.t[i - 1]) / (traj.t[i] - traj.t[i - 1]);
  const Pose2D& a = traj.pose[i - 1];
  const Pose2D& b = traj.pose[i];
  return Pose2D{a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.yaw + w * angleDifference(b.yaw, a.yaw)};
}

}  // namespace asc_fish
