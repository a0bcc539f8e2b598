#include "asc_fish/core/tracking/pose_tracker.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/sysid/recording.h"

namespace asc_fish {
namespace {

void require(bool ok, const char* option, const char* range) {
  if (!ok) throw std::invalid_argument(std::string("PoseTracker: ") + option + " must be " + range);
}

}  // namespace

const char* rejectionName(PoseRejection r) {
  switch (r) {
    case PoseRejection::kNone: return "none";
    case PoseRejection::kNonFinite: return "non_finite";
    case PoseRejection::kBadOrientation: return "bad_orientation";
    case PoseRejection::kDuplicate: return "duplicate";
    case PoseRejection::kOutOfOrder: return "out_of_order";
    case PoseRejection::kJump: return "jump";
    case PoseRejection::kYawJump: return "yaw_jump";
  }
  return "unknown";
}

PoseTracker::PoseTracker(const PoseTrackerOptions& o) : options_(o) {
  require(std::isfinite(o.marker.x) && std::isfinite(o.marker.y) && std::isfinite(o.marker.yaw), "marker", "finite");
  require(o.window > 0.0 && std::isfinite(o.window), "window", "> 0 s");
  require(o.fit_order == 1 || o.fit_order == 2, "fit_order", "1 or 2");
  require(o.delay >= 0.0 && o.delay <= o.window, "delay", "in [0, window]");
  require(o.max_speed > 0.0 && std::isfinite(o.max_speed), "max_speed", "> 0 m/s");
  require(o.max_yaw_rate > 0.0 && std::isfinite(o.max_yaw_rate), "max_yaw_rate", "> 0 rad/s");
  require(o.position_tolerance >= 0.0 && std::isfinite(o.position_tolerance), "position_tolerance", ">= 0 m");
  require(o.yaw_tolerance >= 0.0 && std::isfinite(o.yaw_tolerance), "yaw_tolerance", ">= 0 rad");
  require(o.timeout > 0.0 && std::isfinite(o.timeout), "timeout", "> 0 s");
  require(o.acquire_poses >= 2, "acquire_poses", ">= 2");
}

void PoseTracker::count(PoseRejection r, const std::string& detail) {
  ++counts_.rejected;
  ++counts_.by_reason[static_cast<std::size_t>(r)];
  if (isOutlier(r)) ++counts_.outliers;
  last_reason_ = std::string(rejectionName(r)) + ": " + detail;
}

void PoseTracker::reject(PoseRejection r, const std::string& detail) { count(r, detail); }

PoseRejection PoseTracker::gate(const Sample& from, const Sample& to, std::string* detail) const {
  const double dt = to.t - from.t;
  const double moved = std::hypot(to.x - from.x, to.y - from.y);
  std::ostringstream d;
  d.precision(3);
  if (moved > options_.max_speed * dt + options_.position_tolerance) {
    d << "moved " << moved << " m in " << dt << " s (max_speed " << options_.max_speed << " m/s + position_tolerance "
      << options_.position_tolerance << " m)";
    *detail = d.str();
    return PoseRejection::kJump;
  }
  const double turned = std::abs(to.yaw - from.yaw);
  if (turned > options_.max_yaw_rate * dt + options_.yaw_tolerance) {
    d << "turned " << turned << " rad in " << dt << " s (max_yaw_rate " << options_.max_yaw_rate
      << " rad/s + yaw_tolerance " << options_.yaw_tolerance << " rad)";
    *detail = d.str();
    return PoseRejection::kYawJump;
  }
  return PoseRejection::kNone;
}

bool PoseTracker::expire(double now) {
  if (samples_.empty() || !(now - samples_.back().t > options_.timeout)) return false;
  const bool was_tracking = tracking_;
  if (was_tracking) {
    ++counts_.dropouts;
    std::ostringstream d;
    d.precision(3);
    d << "dropout: no pose for " << now - samples_.back().t << " s (timeout " << options_.timeout << " s)";
    last_reason_ = d.str();
  }
  tracking_ = false;
  samples_.clear();
  return was_tracking;
}

PoseTracker::Result PoseTracker::add(const StampedPose& pose) {
  Result result;
  const Pose2D& m = pose.marker;
  if (!std::isfinite(pose.stamp) || !std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.yaw)) {
    count(result.rejection = PoseRejection::kNonFinite, "a pose with NaN or inf");
    return result;
  }
  if (newest_stamp_ && pose.stamp <= *newest_stamp_) {
    std::ostringstream d;
    d.precision(12);
    d << "stamp " << pose.stamp << " s, newest accepted " << *newest_stamp_ << " s";
    result.rejection = pose.stamp == *newest_stamp_ ? PoseRejection::kDuplicate : PoseRejection::kOutOfOrder;
    count(result.rejection, d.str());
    return result;
  }
  expire(pose.stamp);  // a gap longer than the timeout: a dropout, and this pose starts the acquisition
  const Pose2D head = headPose(m, options_.marker);
  Sample s{pose.stamp, head.x, head.y, head.yaw};
  if (!samples_.empty()) {
    const Sample& last = samples_.back();
    s.yaw = last.yaw + angleDifference(head.yaw, last.yaw);  // unwrapped: the fit sees no 2 pi step
    std::string detail;
    const PoseRejection r = gate(last, s, &detail);
    if (r != PoseRejection::kNone) {
      count(result.rejection = r, detail);
      if (tracking_) return result;
      // Acquiring: the candidates disagree and which one is wrong is unknown; start again from this
      // one (a wrong candidate is then outvoted by the next poses).
      samples_.clear();
      s.yaw = head.yaw;
    }
  }
  samples_.push_back(s);
  newest_stamp_ = s.t;
  ++counts_.accepted;
  if (!tracking_) {
    if (static_cast<int>(samples_.size()) < options_.acquire_poses) return result;
    tracking_ = true;
    ++counts_.acquisitions;
  }
  const std::size_t keep = static_cast<std::size_t>(options_.fit_order) + 1;
  while (samples_.size() > keep && samples_.front().t < s.t - options_.window - 1e-9) samples_.pop_front();
  result.estimate = fit();
  // After a gap the pose `delay` back may be one estimated already: the stamps handed out only
  // increase, so this pose gives none, and the delay is back once the poses have moved on.
  if (last_estimate_ && result.estimate->time <= *last_estimate_) {
    result.estimate.reset();
    return result;
  }
  last_estimate_ = result.estimate->time;
  return result;
}

FishState PoseTracker::fit() const {
  const Sample& newest = samples_.back();
  // The pose the estimate is for: the one nearest `delay` before the newest (the older of two).
  std::size_t at = samples_.size() - 1;
  const double target = newest.t - options_.delay;
  while (at > 0 && std::abs(samples_[at - 1].t - target) <= std::abs(samples_[at].t - target) + 1e-9) --at;
  const Sample& ref = samples_[at];
  const int n = static_cast<int>(samples_.size());
  const int order = std::min(options_.fit_order, n - 1);
  // Time from the estimate's stamp: the polynomial's constant term is the estimate there, its
  // linear term the rate, and the columns stay well scaled whatever the clock's epoch.
  Eigen::MatrixXd a(n, order + 1);
  Eigen::MatrixXd b(n, 3);
  for (int i = 0; i < n; ++i) {
    const Sample& s = samples_[static_cast<std::size_t>(i)];
    const double tau = s.t - ref.t;
    a(i, 0) = 1.0;
    for (int k = 1; k <= order; ++k) a(i, k) = a(i, k - 1) * tau;
    b(i, 0) = s.x;
    b(i, 1) = s.y;
    b(i, 2) = s.yaw - ref.yaw;
  }
  const Eigen::MatrixXd c = a.colPivHouseholderQr().solve(b);
  FishState e;
  e.time = ref.t;
  e.pose = {c(0, 0), c(0, 1), std::remainder(ref.yaw + c(0, 2), 2.0 * M_PI)};
  e.vx_world = c(1, 0);
  e.vy_world = c(1, 1);
  e.yaw_rate = c(1, 2);
  const double cy = std::cos(e.pose.yaw), sy = std::sin(e.pose.yaw);
  e.v_forward = cy * e.vx_world + sy * e.vy_world;
  e.v_lateral = -sy * e.vx_world + cy * e.vy_world;
  return e;
}

void PoseTracker::reset() {
  tracking_ = false;
  samples_.clear();
  newest_stamp_.reset();
  last_estimate_.reset();
}

}  // namespace asc_fish
