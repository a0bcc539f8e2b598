#pragma once
// Recording: what a swimming run of a fish leaves behind, as system identification needs it — the
// servo commands actually sent (one per control tick), the poses an external tracker saw, and,
// when the driver reports them, the joint angles. Times are seconds on one clock (a bag's header
// stamps). Topic names are kept so every complaint names the topic and the time.
//
// Real data is messy: cleanRecording() drops tracker outliers and reports gaps; what it cannot
// repair (time going backwards, a gap longer than allowed, a topic without messages) is refused
// with a RecordingError naming the recording, the topic and the time.
#include <stdexcept>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TimedCommand {
  double t = 0.0;
  JointVector q = JointVector::Zero();
};
struct TimedPose {
  double t = 0.0;
  Pose2D pose;  // head frame (the nose), as fish/odom defines it
};
struct TimedJoints {
  double t = 0.0;
  JointVector q = JointVector::Zero();
};

struct Recording {
  std::string name;  // where it came from (a bag's path), for messages
  std::string command_topic = "/fish/servo_command";
  std::string pose_topic = "/fish/odom";
  std::string joint_topic = "/fish/joint_states";
  std::vector<TimedCommand> commands;
  std::vector<TimedPose> poses;
  std::vector<TimedJoints> joints;  // optional
};

struct CleaningOptions {
  // A tracked position farther than this from the median of its neighbours is an outlier (m). At
  // the fish's 0.2 m/s the nose moves 4 mm per 50 Hz sample, so 0.1 m is far outside swimming.
  double outlier_distance = 0.1;
  // The same for heading (rad).
  double outlier_heading = 0.5;
  int outlier_half_window = 5;  // neighbours on each side for the median
  // Longest gap allowed between messages on one topic (s). Shorter gaps are bridged: commands are
  // held (the servo keeps its last target), poses are interpolated.
  double max_gap = 1.0;
  // At least this many seconds of overlap between commands and poses are needed for a fit.
  double min_duration = 2.0;
};

struct CleaningReport {
  int pose_outliers = 0;
  double longest_command_gap = 0.0;  // s
  double longest_pose_gap = 0.0;     // s
  std::vector<std::string> notes;    // human-readable, one per finding
};

// Checks order and gaps and removes tracker outliers. Throws RecordingError (recording, topic,
// time) on an empty topic, non-finite values, time going backwards (a clock jump) or a gap longer
// than options.max_gap, and when commands and poses overlap less than options.min_duration.
Recording cleanRecording(const Recording& raw, const CleaningOptions& options, CleaningReport* report);

// Linear interpolation of the tracked pose at time t (heading interpolated on the circle); t is
// clamped to the recorded span. poses must be sorted and non-empty.
Pose2D poseAt(const std::vector<TimedPose>& poses, double t);

// The angle a - b wrapped to (-pi, pi].
double angleDifference(double a, double b);

}  // namespace asc_fish
