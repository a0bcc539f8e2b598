#include "asc_fish/core/tracking/tracker_emulator.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace asc_fish {
namespace {

void require(bool ok, const char* option, const char* range) {
  if (!ok) throw std::invalid_argument(std::string("TrackerEmulator: ") + option + " must be " + range);
}

bool finiteAtLeast(double v, double lo) { return std::isfinite(v) && v >= lo; }

}  // namespace

TrackerEmulator::TrackerEmulator(const TrackerEmulatorOptions& o) : options_(o), rng_(o.seed) {
  require(std::isfinite(o.rate) && o.rate > 0.0, "rate", "> 0 Hz");
  require(finiteAtLeast(o.position_noise, 0.0), "position_noise", ">= 0 m");
  require(finiteAtLeast(o.heading_noise, 0.0), "heading_noise", ">= 0 rad");
  require(finiteAtLeast(o.latency, 0.0), "latency", ">= 0 s");
  require(finiteAtLeast(o.dropout_probability, 0.0) && o.dropout_probability < 1.0, "dropout_probability", "in [0, 1)");
  require(finiteAtLeast(o.dropout_burst, 0.0), "dropout_burst", ">= 0 s");
  require(std::isfinite(o.marker.x) && std::isfinite(o.marker.y) && std::isfinite(o.marker.yaw), "marker", "finite");
}

void TrackerEmulator::addTruth(double t, const Pose2D& head) {
  if (!started_ || t < last_truth_) {
    started_ = true;
    next_sample_ = t;
    dropout_until_ = t;
    pending_.clear();
  }
  last_truth_ = t;
  // A tiny slack: sample times on a float grid must not miss the state stamped on them.
  if (t < next_sample_ - 1e-9) return;
  const double period = 1.0 / options_.rate;
  next_sample_ += period;
  if (next_sample_ <= t) next_sample_ = t + period;  // truth came slower than the rate: no backlog
  if (t < dropout_until_ - 1e-9) {
    ++dropped_;
    return;
  }
  if (options_.dropout_probability > 0.0 && rng_.uniform() < options_.dropout_probability) {
    dropout_until_ = t + options_.dropout_burst;
    ++dropped_;
    return;
  }
  Pose2D m = markerPose(head, options_.marker);
  m.x += options_.position_noise * rng_.normal();
  m.y += options_.position_noise * rng_.normal();
  m.yaw = std::remainder(m.yaw + options_.heading_noise * rng_.normal(), 2.0 * M_PI);
  pending_.push_back(StampedPose{t, m});
  ++taken_;
}

std::vector<StampedPose> TrackerEmulator::takeDue(double now) {
  std::vector<StampedPose> due;
  while (!pending_.empty() && pending_.front().stamp + options_.latency <= now + 1e-9) {
    due.push_back(pending_.front());
    pending_.pop_front();
  }
  return due;
}

}  // namespace asc_fish
