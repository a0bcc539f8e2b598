#pragma once
// PoseTracker: the fish's state from an external tracker's stamped poses (motion capture, a camera
// with a fiducial), which give neither a velocity nor the nose. Each pose is of the marker, stamped
// with the time it was taken (not its arrival: trackers report late); each estimate is of the head
// frame at one pose's stamp (time = that stamp, increasing): the nose position, heading, world and
// body velocity and yaw rate.
//
// Estimator: a least-squares polynomial in time (order 1 or 2) fitted to the nose's x, y and
// unwrapped yaw over the last `window` seconds, evaluated at the stamp of the pose nearest `delay`
// before the newest. It takes the stamps as they are, so jittered or missing samples (a dropout, a
// rejected outlier) weigh as they should, where a fixed-gain (alpha-beta) filter assumes a rate; it
// has no state to diverge. The fish's head swings sideways at the tail beat (about 0.3 m/s at
// 1.1 Hz on the hand gait), and any causal estimate of that lags by about half its span; evaluated
// at the window's middle pose (delay = window / 2, the default) the line has no lag and the estimate
// is of an older stamp instead, which is what it says (docs/tracker.md has the measured trade-off).
//
// What is refused, each with its reason (PoseRejection): a non-finite pose; a stamp equal to the
// newest accepted one (a duplicate) or older (out of order); a pose farther from the previous one
// than max_speed (or max_yaw_rate) allows in the time between them, plus the noise tolerance (an
// outlier, a marker swap or reflection). No accepted pose for longer than `timeout` is a dropout: the
// estimate is invalid (nothing is extrapolated) until `acquire_poses` consecutive poses agree with
// one another. An outlier does not move the reference, so after a wrong pose the next good one is
// still accepted; if the track itself was wrong, nothing is accepted until the timeout, and the
// re-acquisition starts from the poses then seen.
#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <string>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/tracking/marker_offset.h"

namespace asc_fish {

enum class PoseRejection {
  kNone = 0,
  kNonFinite,       // NaN or inf in the stamp or the pose
  kBadOrientation,  // the caller's: e.g. a quaternion that is not a rotation
  kDuplicate,       // the stamp of the newest accepted pose again
  kOutOfOrder,      // older than the newest accepted pose
  kJump,            // moved faster than max_speed
  kYawJump,         // turned faster than max_yaw_rate
};
constexpr std::size_t kNumPoseRejections = 7;
// "non_finite", "bad_orientation", "duplicate", "out_of_order", "jump", "yaw_jump" ("none").
const char* rejectionName(PoseRejection r);
inline bool isOutlier(PoseRejection r) { return r == PoseRejection::kJump || r == PoseRejection::kYawJump; }

struct PoseTrackerOptions {
  MarkerOffset marker;
  double window = 0.16;              // s, the fit's span (at least order + 1 poses are used)
  int fit_order = 1;                 // 1: a line (velocity), 2: a parabola (velocity and acceleration)
  // s, in [0, window]: the estimate is for the pose nearest this much before the newest one (0: the
  // newest, a filter; window / 2: the window's middle pose, a smoother without the fit's lag, for
  // that much more latency). It is stamped with that pose's stamp.
  double delay = 0.08;
  double max_speed = 1.0;            // m/s, faster than the fish swims: a farther pose is an outlier
  double max_yaw_rate = 15.0;        // rad/s, likewise for the heading
  double position_tolerance = 0.03;  // m, the gate's allowance for noise (a few sigma)
  double yaw_tolerance = 0.3;        // rad
  double timeout = 0.5;              // s without an accepted pose: the estimate is invalid
  int acquire_poses = 3;             // consecutive agreeing poses that make it valid again
};

struct StampedPose {
  double stamp = 0.0;  // s, when the pose was taken
  Pose2D marker;       // the marker's world pose
};

struct PoseTrackerCounts {
  std::size_t accepted = 0;
  std::size_t rejected = 0;  // all rejections
  std::size_t outliers = 0;  // kJump + kYawJump
  std::size_t dropouts = 0;  // times the estimate went invalid for want of poses
  std::size_t acquisitions = 0;  // times it became valid
  std::array<std::size_t, kNumPoseRejections> by_reason{};
  std::size_t of(PoseRejection r) const { return by_reason[static_cast<std::size_t>(r)]; }
};

class PoseTracker {
 public:
  // Throws std::invalid_argument naming the option out of range.
  explicit PoseTracker(const PoseTrackerOptions& options = PoseTrackerOptions());

  struct Result {
    PoseRejection rejection = PoseRejection::kNone;  // kNone: accepted
    // When accepted and the track is valid: at the stamp (time) of the pose `delay` before this one.
    std::optional<FishState> estimate;
  };
  Result add(const StampedPose& pose);
  // At time `now` (the stamps' clock): no accepted pose for longer than the timeout makes the
  // estimate invalid (a dropout, counted once). Returns true when it went invalid now.
  bool expire(double now);
  // Counts a rejection the caller found (kBadOrientation) with its detail.
  void reject(PoseRejection r, const std::string& detail);

  bool valid() const { return tracking_; }
  const PoseTrackerCounts& counts() const { return counts_; }
  // The last rejection or dropout, named with its figures ("" before the first).
  const std::string& lastReason() const { return last_reason_; }
  const PoseTrackerOptions& options() const { return options_; }
  // Forgets the track and every stamp (a new session); the counts stay.
  void reset();

 private:
  struct Sample {
    double t;
    double x, y, yaw;  // the nose; yaw unwrapped along the samples
  };
  PoseRejection gate(const Sample& from, const Sample& to, std::string* detail) const;
  FishState fit() const;
  void count(PoseRejection r, const std::string& detail);

  PoseTrackerOptions options_;
  bool tracking_ = false;
  std::deque<Sample> samples_;  // tracking: the fit's history; acquiring: the agreeing candidates
  std::optional<double> newest_stamp_;  // of any accepted pose, kept across a dropout
  std::optional<double> last_estimate_;  // the stamp of the last estimate handed out
  PoseTrackerCounts counts_;
  std::string last_reason_;
};

}  // namespace asc_fish
