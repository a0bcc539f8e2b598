#pragma once
// TrackedView: the fish as a controller sees it in the rehearsal tank or on a real fish, for an
// in-process episode: the pose and velocities of the newest estimate tracker_odom makes of the tank's
// motion capture (TrackerEmulator: its rate, noise, latency and dropouts; then PoseTracker, whose
// estimate is of a stamp about 0.1 s old), with the joints as they are. The tank's episodes are
// steered on that estimate, the in-process ones on the truth; this is what separates the two.
#include <optional>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/tracking/pose_tracker.h"
#include "asc_fish/core/tracking/tracker_emulator.h"

namespace asc_fish {

struct EpisodeTracking {
  TrackerEmulatorOptions emulator;  // the rehearsal tank's defaults (tank.launch); seed it per episode
  PoseTrackerOptions tracker;       // tracker_odom's defaults
};

class TrackedView {
 public:
  // Throws std::invalid_argument naming a tracker option out of range.
  explicit TrackedView(const EpisodeTracking& tracking);
  // The fish at rest at `s` for `seconds` before s.time: the tracker has it when the episode starts,
  // as after a placement or a return.
  void settle(const FishState& s, double seconds);
  // The truth at s.time (non-decreasing): what is seen then, s with the newest estimate's pose and
  // velocities; s itself until the tracker first has the fish. A dropout keeps the last estimate (the
  // odometry that stopped coming is the newest the controller has).
  FishState see(const FishState& s);
  // The newest estimate, if any (its time is its stamp).
  const std::optional<FishState>& newest() const { return newest_; }
  // The last see() brought a new estimate; the track is valid (not dropped for want of poses).
  bool fresh() const { return fresh_; }
  bool valid() const { return tracker_.valid(); }

 private:
  TrackerEmulator emulator_;
  PoseTracker tracker_;
  std::optional<FishState> newest_;
  bool fresh_ = false;
};

}  // namespace asc_fish
