#include "asc_fish/core/sysid/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {
namespace {

void requirePositive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("error scale ") + name + " must be a positive number, got " +
                                std::to_string(v));
  }
}

// The RMS and mean errors of a summary from their sums: p2 and h2 (squared position and heading
// errors) over its samples, v, sp and speed over its velocity samples. One recording and several
// combined end the same way.
void setFromSums(TrajectoryErrorSummary* s, double p2, double h2, double v, double sp, double speed) {
  if (s->samples > 0) {
    s->rms_position = std::sqrt(p2 / s->samples);
    s->rms_heading = std::sqrt(h2 / s->samples);
  }
  if (s->velocity_samples > 0) {
    s->mean_velocity_error = v / s->velocity_samples;
    s->mean_speed_error = sp / s->velocity_samples;
    s->mean_tracked_speed = speed / s->velocity_samples;
  }
}

}  // namespace

void ErrorScales::validate() const {
  requirePositive("position", position);
  requirePositive("heading", heading);
  requirePositive("velocity", velocity);
  requirePositive("velocity_window", velocity_window);
}

void appendTrajectoryResiduals(const Recording& rec, const SimTrajectory& traj, const ErrorScales& scales,
                               std::vector<double>* residuals, TrajectoryErrorSummary* summary) {
  scales.validate();
  if (traj.t.empty()) throw std::invalid_argument("appendTrajectoryResiduals: empty simulated trajectory");
  const double t0 = traj.t.front();
  // The span the replay was meant to cover, also when it diverged before its end.
  const double period = traj.t.size() > 1 ? traj.t[1] - traj.t[0] : 0.0;
  const double t1 = std::min(rec.commands.back().t + period, rec.poses.back().t);
  const double half = 0.5 * scales.velocity_window;
  TrajectoryErrorSummary s;
  double sum_p2 = 0.0, sum_h2 = 0.0, sum_v = 0.0, sum_sp = 0.0, sum_speed = 0.0;
  for (const TimedPose& tracked : rec.poses) {
    if (tracked.t < t0 || tracked.t > t1) continue;
    const Pose2D sim = poseAt(traj, tracked.t);
    const double ex = sim.x - tracked.pose.x, ey = sim.y - tracked.pose.y;
    const double eh = angleDifference(sim.yaw, tracked.pose.yaw);
    residuals->push_back(ex / scales.position);
    residuals->push_back(ey / scales.position);
    residuals->push_back(eh / scales.heading);
    sum_p2 += ex * ex + ey * ey;
    sum_h2 += eh * eh;
    ++s.samples;
    s.final_position_error = std::hypot(ex, ey);
    if (tracked.t - half < t0 || tracked.t + half > t1) continue;
    // Both velocities from the same window, the tracked one from the (interpolated) tracker poses.
    const Pose2D ra = poseAt(rec.poses, tracked.t - half), rb = poseAt(rec.poses, tracked.t + half);
    const Pose2D sa = poseAt(traj, tracked.t - half), sb = poseAt(traj, tracked.t + half);
    const double w = scales.velocity_window;
    const double rvx = (rb.x - ra.x) / w, rvy = (rb.y - ra.y) / w;
    const double svx = (sb.x - sa.x) / w, svy = (sb.y - sa.y) / w;
    residuals->push_back((svx - rvx) / scales.velocity);
    residuals->push_back((svy - rvy) / scales.velocity);
    sum_v += std::hypot(svx - rvx, svy - rvy);
    sum_sp += std::abs(std::hypot(svx, svy) - std::hypot(rvx, rvy));
    sum_speed += std::hypot(rvx, rvy);
    ++s.velocity_samples;
  }
  setFromSums(&s, sum_p2, sum_h2, sum_v, sum_sp, sum_speed);
  if (summary) *summary = s;
}

TrajectoryErrorSummary combine(const std::vector<TrajectoryErrorSummary>& parts) {
  TrajectoryErrorSummary out;
  double p2 = 0.0, h2 = 0.0, v = 0.0, sp = 0.0, speed = 0.0, fin = 0.0;
  for (const auto& s : parts) {
    out.samples += s.samples;
    out.velocity_samples += s.velocity_samples;
    p2 += s.rms_position * s.rms_position * s.samples;
    h2 += s.rms_heading * s.rms_heading * s.samples;
    v += s.mean_velocity_error * s.velocity_samples;
    sp += s.mean_speed_error * s.velocity_samples;
    speed += s.mean_tracked_speed * s.velocity_samples;
    fin = std::max(fin, s.final_position_error);
  }
  setFromSums(&out, p2, h2, v, sp, speed);
  out.final_position_error = fin;  // the worst recording's
  return out;
}

}  // namespace asc_fish
