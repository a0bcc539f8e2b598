// cpg_global on the graph: it publishes at its rate with the right names, answers joint states with
// exactly the core CPG's output, and obeys its services (refusing bad parameters); with a family
// file its commands are the core BearingFamily's blend for the same poses and target.
#include <algorithm>

#include <asc_fish/GetCpgParams.h>
#include <asc_fish/JointCommand.h>
#include <asc_fish/SetCpgParams.h>
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include "asc_fish/core/cpg/bearing_family.h"
#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/ros/episode_marker.h"

namespace asc_fish {
namespace {

struct Collector {
  std::mutex mutex;
  std::vector<JointCommand> msgs;
  void cb(const JointCommand::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    msgs.push_back(*m);
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return msgs.size();
  }
};

bool waitFor(const std::function<bool()>& cond, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::WallTime::now() < end) {
    if (cond()) return true;
    ros::WallDuration(0.005).sleep();
  }
  return cond();
}

TEST(CpgGlobal, TimerNodePublishesAtItsRateWithJointNames) {
  ros::NodeHandle nh;
  Collector c;
  ros::Subscriber sub = nh.subscribe("/timer/cpg_command", 100, &Collector::cb, &c);
  ASSERT_TRUE(waitFor([&] { return c.size() >= 5; }, 20.0)) << "no commands";
  const std::size_t start = c.size();
  ros::WallDuration(2.0).sleep();
  std::lock_guard<std::mutex> lock(c.mutex);
  const std::size_t n = c.msgs.size() - start;
  // The rate from the commands' own stamps, as their median interval (was: the count over 2 s of
  // wall-clock arrivals within +-10 %, which is the scheduler's rate on a loaded machine, not the
  // node's). A late timer callback lengthens one interval and shortens the next (the timer keeps
  // its schedule), so the median stays one period. Slack: 2 ms of the 20 ms period.
  ASSERT_GT(n, 10u) << "the timer node published " << n << " commands in 2 s";
  std::vector<double> gaps;
  for (std::size_t i = start + 1; i < c.msgs.size(); ++i) {
    gaps.push_back((c.msgs[i].header.stamp - c.msgs[i - 1].header.stamp).toSec());
  }
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  EXPECT_NEAR(gaps[gaps.size() / 2], 1.0 / 50.0, 0.002) << "median stamp interval over " << n << " commands";
  double prev = 0.0;
  double maxAbs = 0.0;
  for (std::size_t i = start; i < c.msgs.size(); ++i) {
    const JointCommand& m = c.msgs[i];
    ASSERT_EQ(m.name.size(), 4u);
    ASSERT_EQ(m.position.size(), 4u);
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(m.name[j], jointNames()[j]);
      EXPECT_TRUE(std::isfinite(m.position[j]));
      EXPECT_LE(std::abs(m.position[j]), kJointLimit);
      maxAbs = std::max(maxAbs, std::abs(m.position[j]));
    }
    EXPECT_GT(m.header.stamp.toSec(), prev);
    prev = m.header.stamp.toSec();
  }
  EXPECT_GT(maxAbs, 0.0) << "the CPG never moved";
}

CpgParams stateNodeParams() {
  CpgParams p;
  p.amplitude << 0.2, 0.3, 0.4, 0.5;
  p.frequency = JointVector::Constant(1.1);
  p.phase << -1.5707963267948966, 0.8, 0.8, 0.8;
  p.offset << 0.0, 0.05, 0.0, -0.05;
  return p;
}

class StateNode : public ::testing::Test {
 protected:
  void SetUp() override {
    sub_ = nh_.subscribe("/state/cpg_command", 1000, &Collector::cb, &c_);
    pub_ = nh_.advertise<sensor_msgs::JointState>("/state/joint_states", 1000);
    ASSERT_TRUE(waitFor([&] { return pub_.getNumSubscribers() > 0 && sub_.getNumPublishers() > 0; }, 20.0));
    ASSERT_TRUE(ros::service::waitForService("/cpg_state/get_params", ros::Duration(20.0)));
  }
  // Publishes joint states stamped t0 + k * dt for k in [0, n) and waits for each answer.
  void drive(double t0, double dt, int n) {
    for (int k = 0; k < n; ++k) {
      sensor_msgs::JointState s;
      s.header.stamp = ros::Time(t0 + k * dt);
      s.name = {"joint1", "joint2", "joint3", "joint4"};
      s.position = {0, 0, 0, 0};
      const std::size_t before = c_.size();
      pub_.publish(s);
      ASSERT_TRUE(waitFor([&] { return c_.size() > before; }, 5.0)) << "no answer to state " << k;
    }
  }
  GetCpgParams::Response get() {
    GetCpgParams srv;
    EXPECT_TRUE(ros::service::call("/cpg_state/get_params", srv));
    return srv.response;
  }
  ros::NodeHandle nh_;
  Collector c_;
  ros::Subscriber sub_;
  ros::Publisher pub_;
};

TEST_F(StateNode, AnswersEachStateWithTheCoreCpgOutputAtItsStamp) {
  // A stamp before any other restarts the CPG, so the node matches a fresh core CPG exactly.
  drive(0.001, 0.02, 150);
  std::lock_guard<std::mutex> lock(c_.mutex);
  ASSERT_EQ(c_.msgs.size(), 150u);
  HopfCpg core(stateNodeParams());
  for (int k = 0; k < 150; ++k) {
    if (k > 0) core.step(0.02);
    const JointCommand& m = c_.msgs[k];
    EXPECT_NEAR(m.header.stamp.toSec(), 0.001 + k * 0.02, 1e-9);
    for (int j = 0; j < 4; ++j) ASSERT_NEAR(m.position[j], core.output()(j), 1e-9) << "tick " << k << " joint " << j;
  }
}

TEST_F(StateNode, ALockstepResendIsAnsweredWithTheSameCommandAndNoExtraStep) {
  // A lockstep simulator sends a state again when no servo command came for it: the first answer
  // (or what followed from it) was lost, e.g. published before servo_mux had connected. Dropping
  // the repeat stalled the graph for good; it is answered with the same command, the CPG neither
  // restarted nor stepped (the stamps go back first, so the CPG starts as a fresh core one).
  const double t0 = 0.0005, dt = 0.02;
  const int ticks = 10, repeated = 5;
  for (int k = 0; k < ticks; ++k) {
    for (int copy = 0; copy < (k == repeated ? 2 : 1); ++copy) {
      sensor_msgs::JointState s;
      s.header.stamp = ros::Time(t0 + k * dt);
      s.name = {"joint1", "joint2", "joint3", "joint4"};
      s.position = {0, 0, 0, 0};
      const std::size_t before = c_.size();
      pub_.publish(s);
      ASSERT_TRUE(waitFor([&] { return c_.size() > before; }, 5.0)) << "no answer to state " << k << " copy " << copy;
    }
  }
  std::lock_guard<std::mutex> lock(c_.mutex);
  ASSERT_EQ(c_.msgs.size(), static_cast<std::size_t>(ticks + 1));
  const JointCommand& first = c_.msgs[repeated];
  const JointCommand& again = c_.msgs[repeated + 1];
  EXPECT_EQ(again.header.stamp, first.header.stamp);
  EXPECT_EQ(again.header.frame_id, first.header.frame_id);
  EXPECT_EQ(again.position, first.position);
  HopfCpg core(stateNodeParams());
  for (int k = 0, i = 0; k < ticks; ++k, ++i) {
    if (k > 0) core.step(dt);
    if (k == repeated + 1) ++i;  // past the repeat
    for (int j = 0; j < 4; ++j) ASSERT_NEAR(c_.msgs[i].position[j], core.output()(j), 1e-9) << "tick " << k;
  }
}

TEST_F(StateNode, RestartStartsTheNextTickFromTheCoresResetStateAndMarksIt) {
  // A real fish has no simulator to mark its episodes: ~restart is the trainer's episode start, with
  // time going on (no stamp goes back here after the first tick).
  const double t0 = 1000.0005, dt = 0.02;
  const int before = 30, after = 20;
  drive(t0, dt, before);
  std_srvs::Trigger restart;
  ASSERT_TRUE(ros::service::call("/cpg_state/restart", restart));
  EXPECT_TRUE(restart.response.success) << restart.response.message;
  drive(t0 + before * dt, dt, after);
  std::lock_guard<std::mutex> lock(c_.mutex);
  ASSERT_GE(c_.msgs.size(), static_cast<std::size_t>(before + after));
  const std::size_t first = c_.msgs.size() - after;
  const GetCpgParams::Response r = [&] {
    GetCpgParams srv;
    EXPECT_TRUE(ros::service::call("/cpg_state/get_params", srv));
    return srv.response;
  }();
  Eigen::VectorXd active(16);
  for (int i = 0; i < 16; ++i) active(i) = r.active[i];
  HopfCpg core(CpgParams::fromVector(active));
  EXPECT_FALSE(isEpisodeStart(c_.msgs[first - 1].header)) << "the tick before the restart";
  EXPECT_TRUE(isEpisodeStart(c_.msgs[first].header)) << "the restarted tick carries the episode-start marker";
  // The old oscillator state, 0.6 s on, is far from the reset state: the restart is not a no-op.
  double jump = 0.0;
  for (int j = 0; j < 4; ++j) jump = std::max(jump, std::abs(c_.msgs[first - 1].position[j] - core.output()(j)));
  EXPECT_GT(jump, 0.05) << "the state before the restart is the reset state already";
  for (int k = 0; k < after; ++k) {
    if (k > 0) core.step(dt);
    const JointCommand& m = c_.msgs[first + k];
    if (k > 0) {
      EXPECT_FALSE(isEpisodeStart(m.header)) << "tick " << k << " after the restart";
    }
    for (int j = 0; j < 4; ++j) ASSERT_NEAR(m.position[j], core.output()(j), 1e-9) << "tick " << k << " joint " << j;
  }
}

TEST_F(StateNode, SetGetAndRefuse) {
  GetCpgParams::Response r = get();
  const CpgVector v0 = stateNodeParams().toVector();
  for (int i = 0; i < 16; ++i) EXPECT_EQ(r.params[i], v0(i)) << i;
  EXPECT_EQ(r.names[4], "frequency[0] (joint1)");
  EXPECT_FALSE(r.exploration);

  SetCpgParams set;
  CpgVector v = v0;
  v(4) = v(5) = v(6) = v(7) = 2.0;  // 2 Hz
  for (int i = 0; i < 16; ++i) set.request.params[i] = v(i);
  ASSERT_TRUE(ros::service::call("/cpg_state/set_params", set));
  EXPECT_TRUE(set.response.success) << set.response.message;
  r = get();
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(r.params[i], v(i)) << i;
    EXPECT_EQ(r.active[i], v(i)) << i;
  }

  // Out of bounds: refused, named, and nothing changes.
  set.request.params[0] = 0.95;
  ASSERT_TRUE(ros::service::call("/cpg_state/set_params", set));
  EXPECT_FALSE(set.response.success);
  EXPECT_NE(set.response.message.find("amplitude[0] (joint1)"), std::string::npos) << set.response.message;
  set.request.params[0] = v(0);
  set.request.params[9] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(ros::service::call("/cpg_state/set_params", set));
  EXPECT_FALSE(set.response.success);
  EXPECT_NE(set.response.message.find("phase[1] (joint2)"), std::string::npos) << set.response.message;
  r = get();
  for (int i = 0; i < 16; ++i) EXPECT_EQ(r.params[i], v(i)) << i;

  // The commands now oscillate at 2 Hz (after the change settles): count zero crossings of joint4.
  drive(100.0, 0.02, 300);  // a later stamp: the CPG continues (no restart)
  {
    std::lock_guard<std::mutex> lock(c_.mutex);
    const std::size_t n = c_.msgs.size();
    int ups = 0;
    double first = 0, last = 0;
    for (std::size_t k = n - 200; k < n; ++k) {
      const double a = c_.msgs[k - 1].position[3] - v(15), b = c_.msgs[k].position[3] - v(15);
      if (a < 0 && b >= 0) {
        const double t = c_.msgs[k].header.stamp.toSec();
        if (ups++ == 0) first = t;
        last = t;
      }
    }
    ASSERT_GE(ups, 6);
    EXPECT_NEAR((ups - 1) / (last - first), 2.0, 0.1);
  }

  // Exploration on: the active parameters differ from the base but stay in the box; off: back.
  std_srvs::SetBool ex;
  ex.request.data = true;
  ASSERT_TRUE(ros::service::call("/cpg_state/set_exploration", ex));
  EXPECT_TRUE(ex.response.success);
  r = get();
  EXPECT_TRUE(r.exploration);
  int differ = 0;
  for (int i = 0; i < 16; ++i) {
    differ += r.active[i] != r.params[i];
    EXPECT_GE(r.active[i], CpgParams::lowerBounds()(i));
    EXPECT_LE(r.active[i], CpgParams::upperBounds()(i));
  }
  EXPECT_GE(differ, 12);
  ex.request.data = false;
  ASSERT_TRUE(ros::service::call("/cpg_state/set_exploration", ex));
  r = get();
  EXPECT_FALSE(r.exploration);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(r.active[i], r.params[i]) << i;
}

TEST(FamilyNode, CommandsAreTheCoreFamilysBlendForTheSamePoses) {
  ros::NodeHandle nh;
  Collector c;
  ros::Subscriber sub = nh.subscribe("/family/cpg_command", 1000, &Collector::cb, &c);
  ros::Publisher state_pub = nh.advertise<sensor_msgs::JointState>("/family/joint_states", 1000);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/family/odom", 1000);
  ros::Publisher target_pub = nh.advertise<geometry_msgs::PointStamped>("/family/target", 1, true);
  ASSERT_TRUE(waitFor([&] {
    return state_pub.getNumSubscribers() > 0 && odom_pub.getNumSubscribers() > 0 &&
           target_pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0;
  }, 20.0));
  const Eigen::Vector2d target(1.0, 1.0);
  geometry_msgs::PointStamped t;
  t.point.x = target.x();
  t.point.y = target.y();
  target_pub.publish(t);
  // Refused: the family sets the parameters every tick.
  ASSERT_TRUE(ros::service::waitForService("/cpg_family/set_params", ros::Duration(20.0)));
  SetCpgParams set;
  ASSERT_TRUE(ros::service::call("/cpg_family/set_params", set));
  EXPECT_FALSE(set.response.success);
  EXPECT_NE(set.response.message.find("family"), std::string::npos) << set.response.message;

  const BearingFamily family = loadBearingFamily(ros::package::getPath("asc_fish") + "/test/ros/family_fixture.yaml");
  // The fish turns left through the target's bearing: the bearing sweeps from +79 deg to about -83 deg,
  // through every set on both sides. Every fifth tick the joint state comes before its odometry.
  const auto episode = [&](double t0, int n, double yaw0) {
    std::vector<Pose2D> poses;
    const std::size_t first = c.size();
    for (int k = 0; k < n; ++k) {
      const Pose2D p{0.004 * k, 0.002 * k, yaw0 + 0.03 * k};
      poses.push_back(p);
      nav_msgs::Odometry o;
      o.header.stamp = ros::Time(t0 + 0.02 * k);
      o.pose.pose.position.x = p.x;
      o.pose.pose.position.y = p.y;
      o.pose.pose.orientation.z = std::sin(p.yaw / 2);
      o.pose.pose.orientation.w = std::cos(p.yaw / 2);
      sensor_msgs::JointState s;
      s.header.stamp = o.header.stamp;
      s.name = {"joint1", "joint2", "joint3", "joint4"};
      s.position = {0, 0, 0, 0};
      const std::size_t before = c.size();
      if (k % 5 == 4) {
        state_pub.publish(s);
        ros::WallDuration(0.02).sleep();
        odom_pub.publish(o);
      } else {
        odom_pub.publish(o);
        ros::WallDuration(0.002).sleep();
        state_pub.publish(s);
      }
      if (!waitFor([&] { return c.size() > before; }, 5.0)) {
        ADD_FAILURE() << "no answer to tick " << k;
        return std::make_pair(-1.0, 1.0);
      }
    }
    // The core family from a fresh CPG on its first set, as Rollout runs it.
    std::lock_guard<std::mutex> lock(c.mutex);
    EXPECT_EQ(c.msgs.size(), first + n);
    HopfCpg core(family.sets[0].params);
    double lo = 0.0, hi = 0.0;
    for (int k = 0; k < n && first + k < c.msgs.size(); ++k) {
      const double bearing = headingError(poses[k], target);
      lo = std::min(lo, bearing);
      hi = std::max(hi, bearing);
      core.setParams(family.at(bearing));
      if (k > 0) core.step(0.02);
      for (int j = 0; j < 4; ++j) {
        EXPECT_NEAR(c.msgs[first + k].position[j], core.output()(j), 1e-9) << "tick " << k << " joint " << j;
      }
    }
    return std::make_pair(lo, hi);
  };
  const auto [min_bearing, max_bearing] = episode(5.0, 100, -0.6);
  // An earlier stamp restarts the CPG: from the family's first set again, whatever it ran last.
  episode(1.0, 30, 1.0);
  EXPECT_GT(max_bearing, 1.1);   // beyond the last set on the left
  EXPECT_LT(min_bearing, -1.1);  // and on the right
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "cpg_global_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
