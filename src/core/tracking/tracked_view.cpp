#include "asc_fish/core/tracking/tracked_view.h"

namespace asc_fish {

TrackedView::TrackedView(const EpisodeTracking& tracking) : emulator_(tracking.emulator), tracker_(tracking.tracker) {}

void TrackedView::settle(const FishState& s, double seconds) {
  const double period = 0.02;
  FishState rest = s;
  rest.vx_world = rest.vy_world = rest.yaw_rate = rest.v_forward = rest.v_lateral = 0.0;
  for (double t = s.time - seconds; t < s.time - 1e-9; t += period) {
    rest.time = t;
    see(rest);
  }
}

FishState TrackedView::see(const FishState& s) {
  emulator_.addTruth(s.time, s.pose);
  fresh_ = false;
  for (const StampedPose& p : emulator_.takeDue(s.time)) {
    PoseTracker::Result r = tracker_.add(p);
    if (r.estimate) {
      newest_ = r.estimate;
      fresh_ = true;
    }
  }
  tracker_.expire(s.time);
  if (!newest_) return s;
  FishState seen = s;
  seen.pose = newest_->pose;
  seen.vx_world = newest_->vx_world;
  seen.vy_world = newest_->vy_world;
  seen.yaw_rate = newest_->yaw_rate;
  seen.v_forward = newest_->v_forward;
  seen.v_lateral = newest_->v_lateral;
  return seen;
}

}  // namespace asc_fish
