// tank_tracker -> tracker_odom -> fish/odom against the simulator's truth at the same stamps, the tf
// source against the simulator's own frame, and bad poses (a 0.5 m jump, NaN, no rotation, a tracker
// that stops) named on /diagnostics with nothing published without a fresh pose.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

struct Recorder {
  std::mutex mutex;
  std::map<ros::Time, nav_msgs::Odometry> truth;
  std::vector<nav_msgs::Odometry> tracked, from_tf, bad;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diagnostics;  // newest per node
};
Recorder rec;

struct Errors {
  std::size_t matched = 0, unmatched = 0;
  double velocity = 0.0, heading = 0.0, position = 0.0;
};

// Each estimate against the truth at its stamp (after the first 2 s of swimming).
Errors compare(const std::vector<nav_msgs::Odometry>& estimates) {
  std::lock_guard<std::mutex> lock(rec.mutex);
  Errors e;
  const ros::Time start = rec.truth.begin()->first + ros::Duration(2.0);
  for (const nav_msgs::Odometry& m : estimates) {
    EXPECT_EQ(m.header.frame_id, "world");
    EXPECT_EQ(m.child_frame_id, "fish/head");
    if (m.header.stamp < start) continue;  // (the test may have missed the first truth)
    const auto it = rec.truth.find(m.header.stamp);
    if (it == rec.truth.end()) {
      ++e.unmatched;
      continue;
    }
    FishState x, s;
    readOdometry(m, &x);
    readOdometry(it->second, &s);
    e.velocity += std::pow(x.vx_world - s.vx_world, 2) + std::pow(x.vy_world - s.vy_world, 2);
    e.position += std::pow(x.pose.x - s.pose.x, 2) + std::pow(x.pose.y - s.pose.y, 2);
    e.heading += std::pow(std::remainder(x.pose.yaw - s.pose.yaw, 2.0 * M_PI), 2);
    ++e.matched;
  }
  if (e.matched > 0) {
    for (double* v : {&e.velocity, &e.position, &e.heading}) *v = std::sqrt(*v / e.matched);
  }
  return e;
}

std::size_t count(const std::vector<nav_msgs::Odometry>& v) {
  std::lock_guard<std::mutex> lock(rec.mutex);
  return v.size();
}

// The value of `key` in the newest diagnostics of `node` ("" when none yet).
std::string diag(const std::string& node, const std::string& key) {
  std::lock_guard<std::mutex> lock(rec.mutex);
  const auto it = rec.diagnostics.find(node);
  if (it == rec.diagnostics.end()) return "";
  for (const auto& kv : it->second.values) {
    if (kv.key == key) return kv.value;
  }
  return "";
}

TEST(TrackerOdom, MotionCaptureStreamGivesTheSimulatorsOdometry) {
  // 8 s of swimming seen through the emulated tracker.
  ASSERT_TRUE(test::waitFor([] { return count(rec.tracked) >= 8 * 25 * 8 / 10; }, 60.0)) << count(rec.tracked);
  const Errors e = compare(rec.tracked);
  std::printf("tracker_odom vs truth: %zu estimates, velocity RMS %.4f m/s, position %.4f m, heading %.4f rad\n",
              e.matched, e.velocity, e.position, e.heading);
  // Stamped with the pose's stamp, which is a simulator tick's: every one has its truth.
  EXPECT_EQ(e.unmatched, 0u);
  EXPECT_GT(e.matched, 100u);
  EXPECT_LT(e.velocity, 0.08);
  EXPECT_LT(e.position, 0.01);
  EXPECT_LT(e.heading, 0.03);
  EXPECT_EQ(diag("/tracker_odom", "outliers"), "0");
  EXPECT_NE(diag("/tracker_odom", "accepted"), "");
}

TEST(TrackerOdom, TfFrameGivesTheSimulatorsOdometry) {
  ASSERT_TRUE(test::waitFor([] { return count(rec.from_tf) >= 200; }, 60.0)) << count(rec.from_tf);
  const Errors e = compare(rec.from_tf);
  std::printf("tracker_odom (tf) vs truth: %zu estimates, velocity RMS %.4f m/s, position %.4f m, heading %.4f rad\n",
              e.matched, e.velocity, e.position, e.heading);
  EXPECT_EQ(e.unmatched, 0u);
  EXPECT_GT(e.matched, 100u);
  // No noise here: what is left is the centred line's smoothing of the head's swing.
  EXPECT_LT(e.velocity, 0.03);
  EXPECT_LT(e.position, 0.004);
  EXPECT_LT(e.heading, 0.02);
}

TEST(TrackerOdom, BadPosesNamedAndNothingWithoutAFreshPose) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<geometry_msgs::PoseStamped>("bad/tracker_pose", 10);
  ASSERT_TRUE(test::waitFor([&] { return pub.getNumSubscribers() > 0; }, 20.0));
  ASSERT_TRUE(test::waitFor([] { return !ros::Time::now().isZero(); }, 20.0));
  ros::Time last_stamp;
  // Poses of a fish at 0.1 m/s along x at 25 Hz of the clock; `dx` added to this one, NaN when asked.
  auto send = [&](double dx, double qw = 1.0) {
    ros::Time now = ros::Time::now();
    while (now <= last_stamp + ros::Duration(0.039)) {
      ros::WallDuration(0.002).sleep();
      now = ros::Time::now();
    }
    last_stamp = now;
    geometry_msgs::PoseStamped p;
    p.header.stamp = now;
    p.header.frame_id = "world";
    p.pose.position.x = 0.1 * now.toSec() + dx;
    p.pose.orientation.w = qw;
    pub.publish(p);
  };
  for (int k = 0; k < 20; ++k) send(0.0);
  // The first two poses acquire; each one after gives an estimate (of the pose two before it).
  ASSERT_TRUE(test::waitFor([] { return count(rec.bad) == 18; }, 20.0)) << count(rec.bad);
  const std::size_t before = count(rec.bad);
  send(0.5);
  send(std::numeric_limits<double>::quiet_NaN());
  send(0.0, 0.0);  // a zero quaternion: no rotation
  send(0.0);       // a good one again, within the timeout: the track goes on
  ASSERT_TRUE(test::waitFor([&] { return count(rec.bad) == before + 1; }, 10.0));
  ASSERT_TRUE(test::waitFor([] { return diag("/tracker_bad", "rejected_bad_orientation") == "1"; }, 10.0));
  EXPECT_EQ(diag("/tracker_bad", "outliers"), "1");
  EXPECT_EQ(diag("/tracker_bad", "rejected_jump"), "1");
  EXPECT_EQ(diag("/tracker_bad", "rejected_non_finite"), "1");
  EXPECT_EQ(diag("/tracker_bad", "dropouts"), "0");
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(count(rec.bad), before + 1);  // none of the bad ones published
  // The tracker stops: after the timeout the dropout is named, and nothing more is published.
  ASSERT_TRUE(test::waitFor([] { return diag("/tracker_bad", "dropouts") == "1"; }, 20.0));
  EXPECT_EQ(diag("/tracker_bad", "valid"), "false");
  EXPECT_EQ(diag("/tracker_bad", "last_reason").rfind("dropout: no pose for", 0), 0u)
      << diag("/tracker_bad", "last_reason");
  {
    std::lock_guard<std::mutex> lock(rec.mutex);
    EXPECT_EQ(rec.diagnostics["/tracker_bad"].level, diagnostic_msgs::DiagnosticStatus::ERROR);
  }
  EXPECT_EQ(count(rec.bad), before + 1);
  // Back: nothing until three poses agree, then fish/odom again.
  send(0.0);
  send(0.0);
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(count(rec.bad), before + 1);
  send(0.0);
  EXPECT_TRUE(test::waitFor([&] { return count(rec.bad) == before + 2; }, 10.0));
  EXPECT_TRUE(test::waitFor([] { return diag("/tracker_bad", "acquisitions") == "2"; }, 10.0));
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "tracker_graph_test");
  ros::NodeHandle nh;
  using namespace asc_fish;
  using OdomCallback = boost::function<void(const nav_msgs::Odometry::ConstPtr&)>;
  auto keep = [](std::vector<nav_msgs::Odometry>* v) -> OdomCallback {
    return [v](const nav_msgs::Odometry::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(rec.mutex);
      v->push_back(*m);
    };
  };
  const OdomCallback on_truth = [](const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(rec.mutex);
    rec.truth[m->header.stamp] = *m;
  };
  ros::Subscriber truth = nh.subscribe<nav_msgs::Odometry>("truth/odom", 100, on_truth);
  ros::Subscriber tracked = nh.subscribe<nav_msgs::Odometry>("fish/odom", 100, keep(&rec.tracked));
  ros::Subscriber from_tf = nh.subscribe<nav_msgs::Odometry>("tf/odom", 100, keep(&rec.from_tf));
  ros::Subscriber bad = nh.subscribe<nav_msgs::Odometry>("bad/odom", 100, keep(&rec.bad));
  ros::Subscriber diags = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100,
      boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
          [](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
            std::lock_guard<std::mutex> lock(rec.mutex);
            for (const auto& s : a->status) rec.diagnostics[s.name] = s;
          }));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
