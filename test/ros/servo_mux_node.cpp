// servo_mux through its topics: the sum on the CPG tick, clamps, rejects counted in /diagnostics,
// e-stop, waiting for the same-tick compensation, and the timer trigger.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "asc_fish/JointCommand.h"
#include "asc_fish/core/sim/fish_types.h"
#include "node_runner.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

// Publishers and a recorder of the servo commands of one mux namespace.
class MuxClient {
 public:
  explicit MuxClient(const std::string& ns) : nh_(ns) {
    cpg_ = nh_.advertise<JointCommand>("fish/cpg_command", 10);
    comp_ = nh_.advertise<JointCommand>("fish/compensation", 10);
    estop_ = nh_.advertise<std_msgs::Bool>("fish/estop", 10, true);
    out_ = nh_.subscribe("fish/servo_command", 100, &MuxClient::onOut, this);
  }
  bool connected() const {
    return cpg_.getNumSubscribers() > 0 && comp_.getNumSubscribers() > 0 &&
           estop_.getNumSubscribers() > 0 && out_.getNumPublishers() > 0;
  }
  void cpg(const std::vector<double>& q, const ros::Time& t,
           std::vector<std::string> names = {"joint1", "joint2", "joint3", "joint4"}) {
    cpg_.publish(make(q, t, names));
  }
  void comp(const std::vector<double>& q, const ros::Time& t) {
    comp_.publish(make(q, t, {"joint1", "joint2", "joint3", "joint4"}));
  }
  void estop(bool on) {
    std_msgs::Bool b;
    b.data = on;
    estop_.publish(b);
  }
  std::vector<JointCommand> received;

 private:
  static JointCommand make(const std::vector<double>& q, const ros::Time& t,
                           const std::vector<std::string>& names) {
    JointCommand m;
    m.header.stamp = t;
    m.name = names;
    m.position = q;
    return m;
  }
  void onOut(const JointCommand::ConstPtr& m) { received.push_back(*m); }
  ros::NodeHandle nh_;
  ros::Publisher cpg_, comp_, estop_;
  ros::Subscriber out_;
};

using test::spinUntil;

const JointCommand* findStamp(const std::vector<JointCommand>& v, const ros::Time& t) {
  for (const auto& m : v) {
    if (m.header.stamp == t) return &m;
  }
  return nullptr;
}

std::map<std::string, std::string> latestDiagnostics(const std::string& status_name, double seconds) {
  std::map<std::string, std::string> values;
  ros::NodeHandle nh;
  bool got = false;
  auto sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        for (const auto& s : a->status) {
          if (s.name != status_name) continue;
          values.clear();
          for (const auto& kv : s.values) values[kv.key] = kv.value;
          got = true;
        }
      });
  spinUntil([&] { return got; }, seconds);
  return values;
}

class ServoMuxNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    direct_ = new MuxClient("direct");
    wait_ = new MuxClient("wait");
    timer_ = new MuxClient("timer");
    ASSERT_TRUE(spinUntil([] { return direct_->connected() && wait_->connected() && timer_->connected(); }, 30.0));
    // A mux's first tick has no previous one to measure dt from, so it does not move (dt = 0):
    // one priming tick each, after which the rate limit (100 rad/s here) does not bind.
    const ros::Time tp = ros::Time::now() - ros::Duration(0.05);
    const std::vector<double> zero{0.0, 0.0, 0.0, 0.0};
    direct_->cpg(zero, tp);
    wait_->cpg(zero, tp);
    wait_->comp(zero, tp);
    ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, tp) && findStamp(wait_->received, tp); }, 10.0));
  }
  static MuxClient* direct_;
  static MuxClient* wait_;
  static MuxClient* timer_;
};
MuxClient* ServoMuxNodeTest::direct_ = nullptr;
MuxClient* ServoMuxNodeTest::wait_ = nullptr;
MuxClient* ServoMuxNodeTest::timer_ = nullptr;

TEST_F(ServoMuxNodeTest, PublishesTheClampedSumOnEachCpgTickWithItsStamp) {
  const ros::Time t0 = ros::Time::now();
  direct_->comp({0.01, -0.02, 0.5, -0.5}, t0);  // the last two beyond K_l = 0.03
  ros::WallDuration(0.05).sleep();
  ros::spinOnce();
  const ros::Time t1 = t0 + ros::Duration(0.02);
  direct_->cpg({0.2, -0.3, 0.1, 2.0}, t1);  // joint4 beyond 50 deg
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t1) != nullptr; }, 5.0));
  const JointCommand& m = *findStamp(direct_->received, t1);
  ASSERT_EQ(m.name, (std::vector<std::string>{"joint1", "joint2", "joint3", "joint4"}));
  ASSERT_EQ(m.position.size(), 4u);
  EXPECT_NEAR(m.position[0], 0.21, 1e-9);
  EXPECT_NEAR(m.position[1], -0.32, 1e-9);
  EXPECT_NEAR(m.position[2], 0.13, 1e-9);
  EXPECT_NEAR(m.position[3], kJointLimit, 1e-9);
}

TEST_F(ServoMuxNodeTest, NamesInAnotherOrderAreMapped) {
  const ros::Time t = ros::Time::now();
  direct_->cpg({0.4, 0.3, 0.2, 0.1}, t, {"joint4", "joint3", "joint2", "joint1"});
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t) != nullptr; }, 5.0));
  const JointCommand& m = *findStamp(direct_->received, t);
  // The compensation of the previous test is still fresh (0.3 s timeout) or zero: within K_l.
  EXPECT_NEAR(m.position[0], 0.1, 0.03 + 1e-9);
  EXPECT_NEAR(m.position[3], 0.4, 0.03 + 1e-9);
}

TEST_F(ServoMuxNodeTest, NanCommandNeverPassesAndIsCounted) {
  const ros::Time t0 = ros::Time::now();
  direct_->cpg({0.2, 0.2, 0.2, 0.2}, t0);
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t0) != nullptr; }, 5.0));
  const double before = findStamp(direct_->received, t0)->position[1];
  const ros::Time t1 = t0 + ros::Duration(0.02);
  direct_->cpg({0.2, std::numeric_limits<double>::quiet_NaN(), 0.2, 0.2}, t1);
  // The tick still happens (a lockstep simulator must not stall), from the last good command.
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t1) != nullptr; }, 5.0));
  for (const auto& m : direct_->received) {
    for (double q : m.position) ASSERT_TRUE(std::isfinite(q));
  }
  EXPECT_DOUBLE_EQ(findStamp(direct_->received, t1)->position[1], before);
}

TEST_F(ServoMuxNodeTest, DiagnosticsCountRejectsPerReason) {
  // Each mux reports under its own node name; only /direct/servo_mux gets these.
  const ros::Time t = ros::Time::now();
  direct_->cpg({0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0}, t);
  direct_->cpg({0.0, 0.0, 0.0}, t, {"joint1", "joint2", "joint3"});
  for (int i = 0; i < 3; ++i) direct_->cpg({0.0, 0.0, 0.0, 0.0}, t, {"joint1", "joint2", "joint2", "joint4"});
  for (int i = 0; i < 2; ++i) direct_->cpg({0.0, 0.0, 0.0, 0.0}, t, {"joint1", "joint2", "joint3", "fin"});
  bool seen = false;
  spinUntil([&] {
    const auto d = latestDiagnostics("/direct/servo_mux", 1.0);
    seen = d.count("rejected_cpg_duplicate_name") && d.at("rejected_cpg_duplicate_name") == "3" &&
           d.at("rejected_cpg_unknown_name") == "2" && std::stoi(d.at("rejected_cpg_non_finite")) >= 1 &&
           d.at("rejected_cpg_wrong_length") == "1";
    return seen;
  }, 10.0);
  EXPECT_TRUE(seen);
}

TEST_F(ServoMuxNodeTest, EstopGoesToTheSafePoseUntilReleased) {
  direct_->estop(true);
  ros::WallDuration(0.1).sleep();
  ros::spinOnce();
  ros::Time t = ros::Time::now();
  for (int i = 0; i < 5; ++i) {
    t += ros::Duration(0.02);
    direct_->cpg({0.5, 0.5, 0.5, 0.5}, t);
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t) != nullptr; }, 5.0));
  const JointCommand& stopped = *findStamp(direct_->received, t);
  EXPECT_NEAR(stopped.position[0], 0.1, 1e-9);
  EXPECT_NEAR(stopped.position[3], -0.1, 1e-9);
  direct_->estop(false);
  ros::WallDuration(0.1).sleep();
  ros::spinOnce();
  t += ros::Duration(0.02);
  direct_->cpg({0.5, 0.5, 0.5, 0.5}, t);
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t) != nullptr; }, 5.0));
  EXPECT_NEAR(findStamp(direct_->received, t)->position[1], 0.5, 1e-9);
}

// Started e-stopped (a real fish in training): the CPG's commands are not passed before a release.
TEST(ServoMuxNodeStartEstopped, HoldsTheSafePoseFromTheStartUntilReleased) {
  MuxClient held("held");
  ASSERT_TRUE(spinUntil([&] { return held.connected(); }, 30.0));
  ros::Time t = ros::Time::now() - ros::Duration(0.2);
  for (int i = 0; i < 6; ++i) {
    t += ros::Duration(0.02);
    held.cpg({0.5, 0.5, 0.5, 0.5}, t);
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(spinUntil([&] { return findStamp(held.received, t) != nullptr; }, 5.0));
  for (const JointCommand& m : held.received) {
    EXPECT_NE(m.position[1], 0.5) << "a CPG command passed before any release, stamp " << m.header.stamp;
  }
  EXPECT_NEAR(findStamp(held.received, t)->position[0], 0.1, 1e-9) << "the safe pose";
  EXPECT_NEAR(findStamp(held.received, t)->position[3], -0.1, 1e-9);
  held.estop(false);
  ros::WallDuration(0.1).sleep();
  ros::spinOnce();
  t += ros::Duration(0.02);
  held.cpg({0.5, 0.5, 0.5, 0.5}, t);
  ASSERT_TRUE(spinUntil([&] { return findStamp(held.received, t) != nullptr; }, 5.0));
  EXPECT_NEAR(findStamp(held.received, t)->position[1], 0.5, 1e-9) << "released";
}

TEST_F(ServoMuxNodeTest, WatchdogMovesToSafePoseWhenCpgStops) {
  const ros::Time t = ros::Time::now();
  direct_->cpg({0.5, 0.5, 0.5, 0.5}, t);
  ASSERT_TRUE(spinUntil([&] { return findStamp(direct_->received, t) != nullptr; }, 5.0));
  // No more CPG: after cpg_timeout (0.3 s) the watchdog ticks toward the safe pose.
  ASSERT_TRUE(spinUntil([&] {
    const auto& m = direct_->received.back();
    return m.header.stamp > t + ros::Duration(0.3) && std::abs(m.position[0] - 0.1) < 1e-9 &&
           std::abs(m.position[3] + 0.1) < 1e-9;
  }, 5.0));
}

TEST_F(ServoMuxNodeTest, WaitForCompensationUsesTheSameTick) {
  const ros::Time t = ros::Time::now();
  wait_->cpg({0.2, 0.2, 0.2, 0.2}, t);
  // Nothing may come out before the compensation of this tick.
  spinUntil([] { return false; }, 0.1);
  EXPECT_EQ(findStamp(wait_->received, t), nullptr);
  wait_->comp({0.01, 0.02, -0.01, 0.0}, t);
  ASSERT_TRUE(spinUntil([&] { return findStamp(wait_->received, t) != nullptr; }, 5.0));
  const JointCommand& m = *findStamp(wait_->received, t);
  EXPECT_NEAR(m.position[0], 0.21, 1e-9);
  EXPECT_NEAR(m.position[1], 0.22, 1e-9);
  EXPECT_NEAR(m.position[2], 0.19, 1e-9);
}

TEST_F(ServoMuxNodeTest, WaitForCompensationGivesUpAfterTheWait) {
  const ros::Time t0 = ros::Time::now();
  wait_->comp({0.03, 0.03, 0.03, 0.03}, t0);  // an older tick's compensation, still fresh
  ros::WallDuration(0.05).sleep();
  const ros::Time t1 = t0 + ros::Duration(0.02);
  const ros::WallTime sent = ros::WallTime::now();
  wait_->cpg({0.1, 0.1, 0.1, 0.1}, t1);
  ASSERT_TRUE(spinUntil([&] { return findStamp(wait_->received, t1) != nullptr; }, 5.0));
  EXPECT_GE((ros::WallTime::now() - sent).toSec(), 0.25);  // compensation_wait 0.3 s, not before
  EXPECT_NEAR(findStamp(wait_->received, t1)->position[0], 0.13, 1e-9);
}

TEST_F(ServoMuxNodeTest, TimerTriggerPublishesAtItsRate) {
  timer_->received.clear();
  const ros::Time t = ros::Time::now();
  timer_->cpg({0.3, 0.3, 0.3, 0.3}, t);
  ASSERT_TRUE(spinUntil([&] { return timer_->received.size() >= 10; }, 5.0));
  bool reached = false;
  for (const auto& m : timer_->received) {
    EXPECT_NE(m.header.stamp, t);  // stamped by the timer, not by the CPG
    reached = reached || std::abs(m.position[0] - 0.3) < 1e-9;
  }
  EXPECT_TRUE(reached);
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "servo_mux_node_test"); }
