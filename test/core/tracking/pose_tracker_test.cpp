// PoseTracker: the fish's state from stamped marker poses: motion recovered, and every bad pose
// (a jump, a stale or repeated stamp, NaN) refused with its name, a dropout invalidating the estimate.
#include "asc_fish/core/tracking/pose_tracker.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace asc_fish {
namespace {

constexpr double kRate = 25.0;
const MarkerOffset kMarker{-0.06, 0.01, 0.1};  // behind the nose, a little left, rotated

// A filter: each estimate at the newest pose's stamp (delay 0), over the 0.2 s window.
PoseTrackerOptions options(int order = 1) {
  PoseTrackerOptions o;
  o.marker = kMarker;
  o.fit_order = order;
  o.window = 0.2;
  o.delay = 0.0;
  return o;
}

// The marker's pose when the head frame is at head(t).
StampedPose at(double t, const std::function<Pose2D(double)>& head) { return {t, markerPose(head(t), kMarker)}; }

Pose2D straight(double t) { return {0.3 + 0.2 * t, -0.1 + 0.1 * t, std::atan2(0.1, 0.2)}; }

// A circle of radius 0.5 m at 0.5 rad/s, heading along it (body velocity (0.25, 0), yaw rate 0.5).
Pose2D circle(double t) {
  const double a = 0.5 * t;
  return {0.5 * std::sin(a), 0.5 - 0.5 * std::cos(a), a};
}

TEST(PoseTracker, ConstantVelocityRecoveredAtTheStamp) {
  PoseTracker tracker(options());
  for (int k = 0; k < 50; ++k) {
    const double t = 100.0 + k / kRate;
    const PoseTracker::Result r = tracker.add(at(t, straight));
    EXPECT_EQ(r.rejection, PoseRejection::kNone);
    // Valid only once acquire_poses agree.
    ASSERT_EQ(r.estimate.has_value(), k >= 2) << k;
    if (!r.estimate) continue;
    const FishState& e = *r.estimate;
    const Pose2D truth = straight(t);
    EXPECT_DOUBLE_EQ(e.time, t);
    EXPECT_NEAR(e.pose.x, truth.x, 1e-9);
    EXPECT_NEAR(e.pose.y, truth.y, 1e-9);
    EXPECT_NEAR(e.pose.yaw, truth.yaw, 1e-9);
    EXPECT_NEAR(e.vx_world, 0.2, 1e-7);
    EXPECT_NEAR(e.vy_world, 0.1, 1e-7);
    EXPECT_NEAR(e.v_forward, std::hypot(0.2, 0.1), 1e-7);
    EXPECT_NEAR(e.v_lateral, 0.0, 1e-7);
    EXPECT_NEAR(e.yaw_rate, 0.0, 1e-7);
  }
  EXPECT_EQ(tracker.counts().rejected, 0u);
  EXPECT_EQ(tracker.counts().acquisitions, 1u);
}

TEST(PoseTracker, DelayedEstimateIsOfAnOlderPoseAndStampsOnlyIncrease) {
  PoseTrackerOptions o = options();
  o.window = 0.16;
  o.delay = 0.08;  // the defaults: the middle pose of five at 25 Hz
  PoseTracker tracker(o);
  double last = -1.0;
  std::vector<double> stamps;
  auto feed = [&](double t) {
    const PoseTracker::Result r = tracker.add(at(t, circle));
    if (!r.estimate) return;
    EXPECT_GT(r.estimate->time, last) << t;
    last = r.estimate->time;
    stamps.push_back(last);
    const Pose2D truth = circle(last);
    EXPECT_NEAR(r.estimate->pose.x, truth.x, 1e-3);
    EXPECT_NEAR(r.estimate->yaw_rate, 0.5, 1e-6);
  };
  for (int k = 0; k < 10; ++k) feed(k / kRate);
  EXPECT_NEAR(stamps.back(), 7 / kRate, 1e-12);  // two poses (0.08 s) behind the newest
  // A centred line has no lag on the turn: no lateral velocity, unlike the filter's (next test).
  FishState e;
  for (int k = 10; k < 20; ++k) {
    const PoseTracker::Result r = tracker.add(at(k / kRate, circle));
    if (r.estimate) e = *r.estimate;
  }
  EXPECT_NEAR(e.v_lateral, 0.0, 1e-4);
  EXPECT_NEAR(e.v_forward, 0.25, 1e-3);
  // A gap of 0.24 s (a dropout the timeout bridges): the poses after it do not repeat a stamp, and
  // once they have moved on the estimate is two poses behind the newest again.
  last = e.time;
  for (int k = 26; k < 32; ++k) feed(k / kRate);
  EXPECT_EQ(tracker.counts().dropouts, 0u);
  EXPECT_NEAR(stamps.back(), 29 / kRate, 1e-12);
}

TEST(PoseTracker, TurningMotionRecovered) {
  std::array<double, 3> lateral{};
  for (int order : {1, 2}) {
    PoseTracker tracker(options(order));
    FishState e;
    for (int k = 0; k < 100; ++k) {
      const PoseTracker::Result r = tracker.add(at(k / kRate, circle));
      if (r.estimate) e = *r.estimate;
    }
    const Pose2D truth = circle(99 / kRate);
    // A line over the 0.2 s window lags the turn by about half the window (the centripetal
    // acceleration shows as lateral velocity); a parabola follows it but for the third-order term.
    EXPECT_NEAR(e.pose.x, truth.x, 1e-3) << order;
    EXPECT_NEAR(e.pose.y, truth.y, 1e-3) << order;
    EXPECT_NEAR(e.pose.yaw, truth.yaw, 1e-6) << order;
    EXPECT_NEAR(e.yaw_rate, 0.5, 1e-6) << order;
    EXPECT_NEAR(e.v_forward, 0.25, 1e-3) << order;
    EXPECT_NEAR(std::hypot(e.vx_world, e.vy_world), 0.25, 1e-3) << order;
    EXPECT_NEAR(e.v_lateral, 0.0, 2e-2) << order;
    lateral[order] = std::abs(e.v_lateral);
  }
  EXPECT_GT(lateral[1], 5e-3);
  EXPECT_LT(lateral[2], 1e-4);
}

TEST(PoseTracker, HalfMetreJumpRejectedAndTrackKept) {
  PoseTracker tracker(options());
  for (int k = 0; k < 10; ++k) tracker.add(at(k / kRate, straight));
  StampedPose jump = at(10 / kRate, straight);
  jump.marker.x += 0.5;
  const PoseTracker::Result r = tracker.add(jump);
  EXPECT_EQ(r.rejection, PoseRejection::kJump);
  EXPECT_FALSE(r.estimate);
  EXPECT_EQ(tracker.counts().outliers, 1u);
  EXPECT_EQ(tracker.counts().of(PoseRejection::kJump), 1u);
  EXPECT_EQ(tracker.lastReason().rfind("jump: moved 0.5", 0), 0u) << tracker.lastReason();
  EXPECT_TRUE(tracker.valid());
  // The next good pose is accepted, and the velocity is not pulled by the jump.
  const PoseTracker::Result next = tracker.add(at(11 / kRate, straight));
  ASSERT_TRUE(next.estimate);
  EXPECT_NEAR(next.estimate->vx_world, 0.2, 1e-7);
}

TEST(PoseTracker, MarkerFlipRejectedAsYawJump) {
  PoseTracker tracker(options());
  for (int k = 0; k < 10; ++k) tracker.add(at(k / kRate, straight));
  StampedPose flip = at(10 / kRate, straight);
  flip.marker.yaw += M_PI;
  // The nose moves with the flipped heading (the marker is off the nose): a jump in place or in yaw.
  const PoseTracker::Result r = tracker.add(flip);
  EXPECT_TRUE(isOutlier(r.rejection)) << rejectionName(r.rejection);
  PoseTrackerOptions centred = options();
  centred.marker = MarkerOffset{};
  PoseTracker at_nose(centred);
  for (int k = 0; k < 10; ++k) at_nose.add({k / kRate, straight(k / kRate)});
  Pose2D flipped = straight(10 / kRate);
  flipped.yaw += M_PI;
  EXPECT_EQ(at_nose.add({10 / kRate, flipped}).rejection, PoseRejection::kYawJump);
  EXPECT_EQ(at_nose.lastReason().rfind("yaw_jump: turned 3.14", 0), 0u) << at_nose.lastReason();
}

TEST(PoseTracker, DropoutInvalidatesThenReacquires) {
  PoseTracker tracker(options());
  for (int k = 0; k < 10; ++k) tracker.add(at(k / kRate, straight));
  const double last = 9 / kRate;
  EXPECT_FALSE(tracker.expire(last + 0.4));  // within the timeout: still valid
  EXPECT_TRUE(tracker.valid());
  EXPECT_TRUE(tracker.expire(last + 0.51));
  EXPECT_FALSE(tracker.valid());
  EXPECT_FALSE(tracker.expire(last + 0.6));  // counted once
  EXPECT_EQ(tracker.counts().dropouts, 1u);
  EXPECT_EQ(tracker.lastReason().rfind("dropout: no pose for 0.51", 0), 0u) << tracker.lastReason();
  // Nothing is extrapolated: the first poses after it give no estimate until three agree.
  const double back = last + 1.0;
  EXPECT_FALSE(tracker.add(at(back, straight)).estimate);
  EXPECT_FALSE(tracker.add(at(back + 1 / kRate, straight)).estimate);
  const PoseTracker::Result r = tracker.add(at(back + 2 / kRate, straight));
  ASSERT_TRUE(r.estimate);
  EXPECT_NEAR(r.estimate->vx_world, 0.2, 1e-7);  // from the new poses only
  EXPECT_EQ(tracker.counts().acquisitions, 2u);
}

TEST(PoseTracker, GapSeenByTheNextPoseIsADropout) {
  // No expire() call (a node that only reacts to poses): the gap itself invalidates.
  PoseTracker tracker(options());
  for (int k = 0; k < 10; ++k) tracker.add(at(k / kRate, straight));
  const PoseTracker::Result r = tracker.add(at(2.0, straight));
  EXPECT_EQ(r.rejection, PoseRejection::kNone);
  EXPECT_FALSE(r.estimate);
  EXPECT_EQ(tracker.counts().dropouts, 1u);
  // A short gap (a lost sample or two) is bridged: the fit spans it.
  PoseTracker bridged(options());
  for (int k = 0; k < 10; ++k) bridged.add(at(k / kRate, straight));
  const PoseTracker::Result b = bridged.add(at(15 / kRate, straight));
  ASSERT_TRUE(b.estimate);
  EXPECT_NEAR(b.estimate->vy_world, 0.1, 1e-7);
  EXPECT_EQ(bridged.counts().dropouts, 0u);
}

TEST(PoseTracker, OutOfOrderAndDuplicateStampsRefused) {
  PoseTracker tracker(options());
  for (int k = 0; k < 10; ++k) tracker.add(at(k / kRate, straight));
  EXPECT_EQ(tracker.add(at(9 / kRate, straight)).rejection, PoseRejection::kDuplicate);
  EXPECT_EQ(tracker.lastReason().rfind("duplicate: stamp 0.36", 0), 0u) << tracker.lastReason();
  // Late and wrong by 0.1 m: refused for its stamp, and it does not bend the estimate.
  StampedPose late = at(8.5 / kRate, straight);
  late.marker.y += 0.1;
  EXPECT_EQ(tracker.add(late).rejection, PoseRejection::kOutOfOrder);
  const PoseTracker::Result r = tracker.add(at(10 / kRate, straight));
  ASSERT_TRUE(r.estimate);
  EXPECT_NEAR(r.estimate->vy_world, 0.1, 1e-7);
  EXPECT_EQ(tracker.counts().of(PoseRejection::kDuplicate), 1u);
  EXPECT_EQ(tracker.counts().of(PoseRejection::kOutOfOrder), 1u);
  EXPECT_EQ(tracker.counts().outliers, 0u);
  // After a dropout an old pose is still out of order.
  tracker.expire(10.0);
  EXPECT_EQ(tracker.add(at(5 / kRate, straight)).rejection, PoseRejection::kOutOfOrder);
}

TEST(PoseTracker, HeadingThroughPlusMinusPiIsContinuous) {
  // Turning at 1 rad/s through yaw = pi: no 2 pi step in the yaw rate, the heading stays wrapped.
  auto through_pi = [](double t) { return Pose2D{0.0, 0.0, 3.0 + 1.0 * t}; };
  PoseTracker tracker(options(2));
  int seen = 0;
  for (int k = 0; k < 20; ++k) {
    const PoseTracker::Result r = tracker.add(at(k / kRate, through_pi));
    ASSERT_EQ(r.rejection, PoseRejection::kNone) << k << " " << tracker.lastReason();
    if (!r.estimate) continue;
    ++seen;
    EXPECT_NEAR(r.estimate->yaw_rate, 1.0, 1e-6) << k;
    EXPECT_GT(r.estimate->pose.yaw, -M_PI);
    EXPECT_LE(r.estimate->pose.yaw, M_PI);
    EXPECT_NEAR(std::remainder(r.estimate->pose.yaw - through_pi(k / kRate).yaw, 2.0 * M_PI), 0.0, 1e-6) << k;
  }
  EXPECT_EQ(seen, 18);
}

TEST(PoseTracker, NonFinitePoseRefused) {
  PoseTracker tracker(options());
  for (int k = 0; k < 5; ++k) tracker.add(at(k / kRate, straight));
  StampedPose bad = at(5 / kRate, straight);
  bad.marker.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(tracker.add(bad).rejection, PoseRejection::kNonFinite);
  bad = at(std::numeric_limits<double>::infinity(), straight);
  EXPECT_EQ(tracker.add(bad).rejection, PoseRejection::kNonFinite);
  tracker.reject(PoseRejection::kBadOrientation, "quaternion norm 0");
  EXPECT_EQ(tracker.lastReason(), "bad_orientation: quaternion norm 0");
  EXPECT_EQ(tracker.counts().rejected, 3u);
  EXPECT_TRUE(tracker.add(at(5 / kRate, straight)).estimate);
}

TEST(PoseTracker, WrongFirstPoseIsOutvotedWhileAcquiring) {
  PoseTracker tracker(options());
  StampedPose wrong = at(0.0, straight);
  wrong.marker.x += 1.0;
  tracker.add(wrong);
  EXPECT_EQ(tracker.add(at(1 / kRate, straight)).rejection, PoseRejection::kJump);
  EXPECT_FALSE(tracker.add(at(2 / kRate, straight)).estimate);
  const PoseTracker::Result r = tracker.add(at(3 / kRate, straight));
  ASSERT_TRUE(r.estimate);
  EXPECT_NEAR(r.estimate->pose.x, straight(3 / kRate).x, 1e-9);
}

TEST(PoseTracker, OptionsOutOfRangeNamed) {
  auto refused = [](const std::function<void(PoseTrackerOptions*)>& set, const std::string& name) {
    PoseTrackerOptions o;
    set(&o);
    try {
      PoseTracker t(o);
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused([](PoseTrackerOptions* o) { o->window = 0.0; }, "window");
  refused([](PoseTrackerOptions* o) { o->fit_order = 3; }, "fit_order");
  refused([](PoseTrackerOptions* o) { o->delay = 2.0 * o->window; }, "delay");
  refused([](PoseTrackerOptions* o) { o->max_speed = -1.0; }, "max_speed");
  refused([](PoseTrackerOptions* o) { o->timeout = std::nan(""); }, "timeout");
  refused([](PoseTrackerOptions* o) { o->acquire_poses = 1; }, "acquire_poses");
  refused([](PoseTrackerOptions* o) { o->marker.x = std::nan(""); }, "marker");
}

}  // namespace
}  // namespace asc_fish
