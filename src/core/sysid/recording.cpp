#include "asc_fish/core/sysid/recording.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace asc_fish {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string where(const Recording& r, const std::string& topic, double t) {
  std::ostringstream s;
  s.precision(6);
  s << std::fixed << "recording '" << r.name << "', topic " << topic << ", t = " << t << " s";
  return s.str();
}

// Refuses what cannot be repaired and returns the longest gap between consecutive stamps.
template <typename Sample>
double checkTimes(const Recording& r, const std::string& topic, const std::vector<Sample>& samples,
                  const CleaningOptions& options) {
  if (samples.empty()) throw RecordingError("recording '" + r.name + "': no messages on topic " + topic);
  double longest = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].t)) throw RecordingError(where(r, topic, samples[i].t) + ": stamp is not finite");
    if (i == 0) continue;
    const double gap = samples[i].t - samples[i - 1].t;
    if (gap < 0.0) {
      std::ostringstream s;
      s << where(r, topic, samples[i - 1].t) << ": time goes back by " << -gap
        << " s at the next message (a clock jump?); split the recording there or fix the stamps";
      throw RecordingError(s.str());
    }
    if (gap > options.max_gap) {
      std::ostringstream s;
      s << where(r, topic, samples[i - 1].t) << ": no message for " << gap << " s (allowed: " << options.max_gap
        << " s; a clock jump or the publisher stopped)";
      throw RecordingError(s.str());
    }
    longest = std::max(longest, gap);
  }
  return longest;
}

double median(std::vector<double> v) {
  const std::size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), v.end());
  return v[n];
}

}  // namespace

double angleDifference(double a, double b) {
  double d = std::fmod(a - b, 2.0 * kPi);
  if (d > kPi) d -= 2.0 * kPi;
  if (d <= -kPi) d += 2.0 * kPi;
  return d;
}

Pose2D poseAt(const std::vector<TimedPose>& poses, double t) {
  if (t <= poses.front().t) return poses.front().pose;
  if (t >= poses.back().t) return poses.back().pose;
  const auto it = std::upper_bound(poses.begin(), poses.end(), t,
                                   [](double value, const TimedPose& p) { return value < p.t; });
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double span = b.t - a.t;
  const double w = span > 0.0 ? (t - a.t) / span : 0.0;
  Pose2D p;
  p.x = a.pose.x + w * (b.pose.x - a.pose.x);
  p.y = a.pose.y + w * (b.pose.y - a.pose.y);
  p.yaw = a.pose.yaw + w * angleDifference(b.pose.yaw, a.pose.yaw);
  return p;
}

Recording cleanRecording(const Recording& raw, const CleaningOptions& options, CleaningReport* report) {
  if (!(options.outlier_distance > 0.0) || !(options.outlier_heading > 0.0) || options.outlier_half_window < 1 ||
      !(options.max_gap > 0.0) || !(options.min_duration >= 0.0)) {
    throw std::invalid_argument(
        "CleaningOptions: outlier_distance, outlier_heading and max_gap must be > 0, outlier_half_window >= 1, "
        "min_duration >= 0");
  }
  CleaningReport local;
  CleaningReport& rep = report ? *report : local;
  rep = CleaningReport{};
  for (const auto& c : raw.commands) {
    if (!c.q.allFinite()) throw RecordingError(where(raw, raw.command_topic, c.t) + ": command is not finite");
  }
  for (const auto& p : raw.poses) {
    if (!std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) || !std::isfinite(p.pose.yaw)) {
      throw RecordingError(where(raw, raw.pose_topic, p.t) + ": pose is not finite");
    }
  }
  rep.longest_command_gap = checkTimes(raw, raw.command_topic, raw.commands, options);
  rep.longest_pose_gap = checkTimes(raw, raw.pose_topic, raw.poses, options);
  if (!raw.joints.empty()) checkTimes(raw, raw.joint_topic, raw.joints, options);

  Recording out = raw;
  out.poses.clear();
  const int n = static_cast<int>(raw.poses.size());
  const int h = options.outlier_half_window;
  // A tracker outlier is one sample (or a few) far from where its neighbours put the fish; the
  // median of the neighbours ignores the outliers among them as long as they are a minority.
  for (int i = 0; i < n; ++i) {
    std::vector<double> xs, ys, dyaw;
    for (int j = std::max(0, i - h); j <= std::min(n - 1, i + h); ++j) {
      if (j == i) continue;
      xs.push_back(raw.poses[j].pose.x);
      ys.push_back(raw.poses[j].pose.y);
      dyaw.push_back(angleDifference(raw.poses[j].pose.yaw, raw.poses[i].pose.yaw));
    }
    const Pose2D& p = raw.poses[i].pose;
    bool outlier = false;
    if (!xs.empty()) {
      const double dist = std::hypot(p.x - median(xs), p.y - median(ys));
      outlier = dist > options.outlier_distance || std::abs(median(dyaw)) > options.outlier_heading;
    }
    if (outlier) {
      ++rep.pose_outliers;
      if (rep.pose_outliers <= 5) rep.notes.push_back(where(raw, raw.pose_topic, raw.poses[i].t) + ": tracker outlier dropped");
    } else {
      out.poses.push_back(raw.poses[i]);
    }
  }
  if (rep.pose_outliers > 5) {
    rep.notes.push_back("recording '" + raw.name + "': " + std::to_string(rep.pose_outliers) + " tracker outliers dropped in all");
  }
  if (out.poses.size() < 2) throw RecordingError("recording '" + raw.name + "', topic " + raw.pose_topic + ": fewer than two usable poses");
  const double start = std::max(out.commands.front().t, out.poses.front().t);
  const double end = std::min(out.commands.back().t, out.poses.back().t);
  if (end - start < options.min_duration) {
    std::ostringstream s;
    s << "recording '" << raw.name << "': commands (" << raw.command_topic << ", " << out.commands.front().t << " to "
      << out.commands.back().t << " s) and poses (" << raw.pose_topic << ", " << out.poses.front().t << " to "
      << out.poses.back().t << " s) overlap for " << std::max(0.0, end - start) << " s; at least "
      << options.min_duration << " s are needed";
    throw RecordingError(s.str());
  }
  if (rep.longest_pose_gap > 0.1) {
    std::ostringstream s;
    s << "recording '" << raw.name << "', topic " << raw.pose_topic << ": longest gap " << rep.longest_pose_gap
      << " s (interpolated)";
    rep.notes.push_back(s.str());
  }
  if (rep.longest_command_gap > 0.1) {
    std::ostringstream s;
    s << "recording '" << raw.name << "', topic " << raw.command_topic << ": longest gap " << rep.longest_command_gap
      << " s (last command held)";
    rep.notes.push_back(s.str());
  }
  return out;
}

}  // namespace asc_fish
