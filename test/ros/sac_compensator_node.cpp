// rostest of the sac_compensator node: fake inputs in, /fish/compensation checked for bounds,
// stamps and names, zero when inputs are missing, stale or invalid, and the services.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>

#include "asc_fish/FilePath.h"
#include "asc_fish/JointCommand.h"
#include "asc_fish/SetupLearner.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/learning/learner_config.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/observation_noise_msg.h"

#include "rostest_support.h"

namespace {

constexpr double kKl = 0.02;

class SacCompensatorNodeTest : public testing::Test {
 protected:
  void SetUp() override {
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("/fish/odom", 10);
    joints_pub_ = nh_.advertise<sensor_msgs::JointState>("/fish/joint_states", 10);
    target_pub_ = nh_.advertise<geometry_msgs::PointStamped>("/fish/target", 1, true);
    cpg_pub_ = nh_.advertise<asc_fish::JointCommand>("/fish/cpg_command", 10);
    sub_ = nh_.subscribe("/fish/compensation", 100, &SacCompensatorNodeTest::onCompensation, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(15.0);
    while ((odom_pub_.getNumSubscribers() == 0 || joints_pub_.getNumSubscribers() == 0 ||
            target_pub_.getNumSubscribers() == 0 || cpg_pub_.getNumSubscribers() == 0 ||
            sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
      ros::spinOnce();
    }
    ASSERT_GT(cpg_pub_.getNumSubscribers(), 0u) << "the node did not come up";
    ASSERT_TRUE(ros::service::waitForService("/sac_compensator/set_learning", 10000));
  }

  void onCompensation(const asc_fish::JointCommand::ConstPtr& msg) { received_.push_back(*msg); }

  void sendOdom(double stamp, double x = 0.5, double vx = 0.1, double yaw_rate = 0.2) {
    nav_msgs::Odometry o;
    o.header.stamp = ros::Time(stamp);
    o.header.frame_id = "world";
    o.child_frame_id = "fish/head";
    o.pose.pose.position.x = x;
    o.pose.pose.position.y = 0.1;
    o.pose.pose.orientation.w = 1.0;
    o.twist.twist.linear.x = vx;
    o.twist.twist.angular.z = yaw_rate;
    odom_pub_.publish(o);
  }
  void sendJoints(double stamp, double q0 = 0.1) {
    sensor_msgs::JointState js;
    js.header.stamp = ros::Time(stamp);
    js.name = {"joint4", "joint3", "joint2", "joint1"};  // any order: matched by name
    js.position = {-0.2, 0.3, -0.1, q0};
    js.velocity = {1.0, -2.0, 0.5, 0.0};
    js.effort = {0.01, 0.02, -0.01, 0.0};
    joints_pub_.publish(js);
  }
  void sendTarget(double x, double y) {
    geometry_msgs::PointStamped p;
    p.header.frame_id = "world";
    p.point.x = x;
    p.point.y = y;
    target_pub_.publish(p);
  }
  // Publishes one tick and waits for the compensation stamped with it.
  asc_fish::JointCommand tick(double stamp) {
    asc_fish::JointCommand c;
    c.header.stamp = ros::Time(stamp);
    c.name = {"joint1", "joint2", "joint3", "joint4"};
    c.position = {0.3, -0.2, 0.1, 0.4};
    ros::WallDuration(0.05).sleep();  // the inputs just published arrive first
    ros::spinOnce();
    cpg_pub_.publish(c);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(5.0);
    while (ros::WallTime::now() < deadline) {
      ros::spinOnce();
      for (const auto& m : received_) {
        if (m.header.stamp == c.header.stamp) return m;
      }
      ros::WallDuration(0.005).sleep();
    }
    ADD_FAILURE() << "no /fish/compensation stamped " << stamp;
    return {};
  }
  static void expectWellFormed(const asc_fish::JointCommand& m) {
    ASSERT_EQ(m.name.size(), 4u);
    ASSERT_EQ(m.position.size(), 4u);
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(m.name[j], "joint" + std::to_string(j + 1));
      EXPECT_TRUE(std::isfinite(m.position[j]));
      EXPECT_LE(std::abs(m.position[j]), kKl);
    }
  }
  static bool allZero(const asc_fish::JointCommand& m) {
    for (double v : m.position) {
      if (v != 0.0) return false;
    }
    return m.position.size() == 4;
  }
  void sendFresh(double stamp) {
    sendOdom(stamp);
    sendJoints(stamp);
  }

  ros::NodeHandle nh_;
  ros::Publisher odom_pub_, joints_pub_, target_pub_, cpg_pub_;
  ros::Subscriber sub_;
  std::vector<asc_fish::JointCommand> received_;
};

TEST_F(SacCompensatorNodeTest, CompensationIsBoundedStampedAndZeroWhenInputsAreMissingOrStale) {
  // Nothing but the tick yet: zero.
  auto m = tick(100.0);
  expectWellFormed(m);
  EXPECT_TRUE(allZero(m));

  // All inputs fresh: a bounded, non-zero compensation with the tick's stamp.
  sendTarget(4.0, 0.0);
  sendFresh(101.0);
  m = tick(101.0);
  expectWellFormed(m);
  EXPECT_FALSE(allZero(m));
  // Deterministic with learning off: the same inputs give the same output.
  sendFresh(101.05);
  const auto again = tick(101.05);
  EXPECT_EQ(again.position, m.position);

  // The odometry stops: ticks 1 s later (timeout 0.2 s) get zero, never the old output.
  sendJoints(102.0);
  m = tick(102.0);
  expectWellFormed(m);
  EXPECT_TRUE(allZero(m));

  // A NaN odometry is dropped: the stored one stays old, so the tick is stale -> zero.
  nav_msgs::Odometry bad;
  bad.header.stamp = ros::Time(103.0);
  bad.pose.pose.position.x = std::nan("");
  bad.pose.pose.orientation.w = 1.0;
  odom_pub_.publish(bad);
  sendJoints(103.0);
  m = tick(103.0);
  EXPECT_TRUE(allZero(m));

  // Fresh again: compensation resumes.
  sendFresh(104.0);
  m = tick(104.0);
  expectWellFormed(m);
  EXPECT_FALSE(allZero(m));
}

TEST_F(SacCompensatorNodeTest, ServicesSaveLoadAndToggleLearning) {
  sendTarget(4.0, 0.0);
  sendFresh(200.0);
  const auto before = tick(200.0);
  ASSERT_FALSE(allZero(before));

  const std::string path = "/tmp/asc_fish_sac_compensator_rostest_policy.bin";
  std::remove(path.c_str());
  asc_fish::FilePath fp;
  fp.request.path = path;
  ASSERT_TRUE(ros::service::call("/sac_compensator/save_policy", fp));
  EXPECT_TRUE(fp.response.success) << fp.response.message;
  EXPECT_TRUE(std::ifstream(path).good());

  // Learning on: exploring samples (different for identical inputs), still bounded, and it learns.
  std_srvs::SetBool sb;
  sb.request.data = true;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  EXPECT_TRUE(sb.response.success);
  std::vector<std::vector<double>> outputs;
  for (int i = 0; i < 12; ++i) {
    const double t = 201.0 + 0.02 * i;
    sendOdom(t, 0.5 + 0.002 * i);
    sendJoints(t);
    const auto m = tick(t);
    expectWellFormed(m);
    outputs.push_back(m.position);
  }
  EXPECT_NE(outputs[0], outputs[1]);
  sb.request.data = false;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  // 11 transitions stored; with batch 4 from 4 on, the policy was updated.
  EXPECT_NE(sb.response.message.find("11 transitions"), std::string::npos) << sb.response.message;
  EXPECT_EQ(sb.response.message.find(" 0 updates"), std::string::npos) << sb.response.message;
  sendFresh(210.0);
  const auto learned = tick(210.0);
  EXPECT_NE(learned.position, before.position) << "learning did not change the policy";

  // Loading the saved policy restores the output from before learning (same inputs, same mean).
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_policy", fp));
  EXPECT_TRUE(fp.response.success) << fp.response.message;
  sendFresh(211.0);
  const auto restored = tick(211.0);
  EXPECT_EQ(restored.position, before.position);

  // The whole learner (the graph trainer's checkpoint): saved, loaded back; a policy file is not one.
  asc_fish::FilePath learner;
  learner.request.path = "/tmp/asc_fish_sac_compensator_rostest_learner.bin";
  ASSERT_TRUE(ros::service::call("/sac_compensator/save_learner", learner));
  EXPECT_TRUE(learner.response.success) << learner.response.message;
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_learner", learner));
  EXPECT_TRUE(learner.response.success) << learner.response.message;
  asc_fish::FilePath not_learner = fp;
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_learner", not_learner));
  EXPECT_FALSE(not_learner.response.success);
  EXPECT_NE(not_learner.response.message.find("bad magic"), std::string::npos) << not_learner.response.message;
  std::remove(learner.request.path.c_str());

  // A missing file is refused with a message naming it; the node keeps running.
  asc_fish::FilePath missing;
  missing.request.path = "/tmp/asc_fish_no_such_policy.bin";
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_policy", missing));
  EXPECT_FALSE(missing.response.success);
  EXPECT_NE(missing.response.message.find("/tmp/asc_fish_no_such_policy.bin"), std::string::npos);

  // A policy of another observation (the in-process trainer's "track" policies): acting, the node
  // takes the file's observation; learning, it refuses to mix observations; the heading file then
  // loads back to the output from before.
  asc_fish::CompensatorConfig track;
  track.observation = "track";
  track.obs_dim = asc_fish::kTrackObsDim;
  track.act_dim = 4;
  track.action_scale = kKl;
  asc_fish::FilePath track_fp;
  track_fp.request.path = "/tmp/asc_fish_sac_compensator_rostest_track.bin";
  // One that does not fit (one action instead of four) is refused and leaves the node as it was.
  asc_fish::CompensatorConfig one_action = track;
  one_action.act_dim = 1;
  asc_fish::makeCompensator(one_action)->save(track_fp.request.path);
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_policy", track_fp));
  EXPECT_FALSE(track_fp.response.success);
  EXPECT_NE(track_fp.response.message.find("act_dim 1"), std::string::npos) << track_fp.response.message;
  sendFresh(211.5);
  EXPECT_EQ(tick(211.5).position, before.position) << "a refused file changed the policy";
  // Saves a policy of `config` to track_fp, has the node load it and returns its output at time t.
  const auto loadedOutput = [&](const asc_fish::CompensatorConfig& config, double t) {
    asc_fish::makeCompensator(config)->save(track_fp.request.path);
    EXPECT_TRUE(ros::service::call("/sac_compensator/load_policy", track_fp));
    EXPECT_TRUE(track_fp.response.success) << track_fp.response.message;
    sendFresh(t);
    const auto out = tick(t);
    expectWellFormed(out);
    return out;
  };
  const auto tracked = loadedOutput(track, 212.0);
  EXPECT_FALSE(allZero(tracked));
  // The same network odd under the mirror (CompensatorConfig::mirror; the file holds it): the node
  // acts with the file's mirror, so the same input gives another output than the plain network's.
  sendFresh(212.25);
  ASSERT_EQ(tick(212.25).position, tracked.position) << "the track input is not steady";
  asc_fish::CompensatorConfig odd = track;
  odd.mirror = asc_fish::mirrorSigns("track");
  const auto mirrored = loadedOutput(odd, 212.5);
  EXPECT_NE(mirrored.position, tracked.position) << "the policy's mirror was not applied";
  // The same again with the course law as its prior (CompensatorConfig::prior; the file holds it).
  asc_fish::CompensatorConfig led = odd;
  led.prior = asc_fish::coursePrior("track", 0.1, kKl);
  EXPECT_NE(loadedOutput(led, 212.75).position, mirrored.position) << "the policy's prior was not applied";
  sb.request.data = true;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_policy", fp));
  EXPECT_FALSE(fp.response.success);
  EXPECT_NE(fp.response.message.find("heading observation; this node learns with track"), std::string::npos)
      << fp.response.message;
  sb.request.data = false;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_policy", fp));
  EXPECT_TRUE(fp.response.success) << fp.response.message;
  sendFresh(213.0);
  EXPECT_EQ(tick(213.0).position, before.position);
  std::remove(track_fp.request.path.c_str());
  std::remove(path.c_str());
}

TEST_F(SacCompensatorNodeTest, SwitchedOffItCompensatesWithZeroAndLearnsNothing) {
  sendTarget(4.0, 0.0);
  sendFresh(300.0);
  const auto on = tick(300.0);
  ASSERT_FALSE(allZero(on));

  std_srvs::SetBool sb;
  sb.request.data = false;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_active", sb));
  EXPECT_TRUE(sb.response.success);
  std_srvs::SetBool learn;
  learn.request.data = true;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", learn));
  const std::string stored_before = learn.response.message.substr(learn.response.message.find(','));
  for (int i = 0; i < 5; ++i) {
    const double t = 301.0 + 0.02 * i;
    sendFresh(t);
    const auto m = tick(t);
    expectWellFormed(m);
    EXPECT_TRUE(allZero(m)) << "inactive, tick " << i;
  }
  learn.request.data = false;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", learn));
  EXPECT_EQ(learn.response.message.substr(learn.response.message.find(',')), stored_before)
      << "transitions were stored while inactive";

  sb.request.data = true;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_active", sb));
  sendFresh(310.0);
  EXPECT_FALSE(allZero(tick(310.0)));
}

// A trainer's learner (~setup_learner): learning, a file of another config is refused naming both;
// not learning, the node takes the file's config; a bad task or updates_per_tick is refused naming
// it, the node unchanged. Last of the node's tests: it leaves the node with the track learner.
TEST_F(SacCompensatorNodeTest, ItTakesATrainersLearnerOnlyWhenNotLearning) {
  using namespace asc_fish;
  CompensatorConfig track;
  track.observation = "track";
  track.obs_dim = observationDim(track.observation);
  track.act_dim = kNumJoints;
  track.mirror = mirrorSigns(track.observation);
  track.prior = coursePrior(track.observation, 0.1, kKl);
  track.prior_weight = 10.0;
  track.update_after = 4;
  track.batch_size = 4;
  const std::string path = "/tmp/asc_fish_sac_compensator_rostest_track_learner.bin";
  makeCompensator(track)->saveLearner(path);
  const std::string task = taskSpecToYaml(loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml"));

  std_srvs::SetBool sb;
  sb.request.data = true;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  SetupLearner setup;
  setup.request.path = path;
  setup.request.task = task;
  setup.request.updates_per_tick = 1;
  ASSERT_TRUE(ros::service::call("/sac_compensator/setup_learner", setup));
  EXPECT_FALSE(setup.response.success);
  for (const char* word : {path.c_str(), "track observation, mirror, prior", "heading observation", "observation track / heading"}) {
    EXPECT_NE(setup.response.message.find(word), std::string::npos) << word << " in: " << setup.response.message;
  }
  FilePath load;
  load.request.path = path;
  ASSERT_TRUE(ros::service::call("/sac_compensator/load_learner", load));
  EXPECT_FALSE(load.response.success) << "load_learner refuses it too";

  sb.request.data = false;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  setup.request.task = "name: [";
  ASSERT_TRUE(ros::service::call("/sac_compensator/setup_learner", setup));
  EXPECT_FALSE(setup.response.success);
  setup.request.task = "name: t\n";
  ASSERT_TRUE(ros::service::call("/sac_compensator/setup_learner", setup));
  EXPECT_FALSE(setup.response.success);
  EXPECT_NE(setup.response.message.find("the task of setup_learner"), std::string::npos) << setup.response.message;
  setup.request.task = task;
  setup.request.updates_per_tick = 101;
  ASSERT_TRUE(ros::service::call("/sac_compensator/setup_learner", setup));
  EXPECT_FALSE(setup.response.success);
  EXPECT_NE(setup.response.message.find("updates_per_tick = 101"), std::string::npos) << setup.response.message;

  setup.request.updates_per_tick = 1;
  ASSERT_TRUE(ros::service::call("/sac_compensator/setup_learner", setup));
  EXPECT_TRUE(setup.response.success) << setup.response.message;
  EXPECT_NE(setup.response.message.find("track observation"), std::string::npos) << setup.response.message;
  // It learns with it: the track observation's transitions are stored.
  sendTarget(4.0, 0.0);
  sb.request.data = true;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  for (int i = 0; i < 6; ++i) {
    const double t = 400.0 + 0.02 * i;
    sendOdom(t, 0.5 + 0.002 * i);
    sendJoints(t);
    expectWellFormed(tick(t));
  }
  sb.request.data = false;
  ASSERT_TRUE(ros::service::call("/sac_compensator/set_learning", sb));
  EXPECT_NE(sb.response.message.find("5 transitions"), std::string::npos) << sb.response.message;
  std::remove(path.c_str());
}

}  // namespace

// The translation every listening node uses (fish_state_msgs.h): no node needed.
TEST(FishStateMsgs, OdometryGivesPoseBodyAndWorldVelocities) {
  nav_msgs::Odometry odom;
  odom.pose.pose.position.x = 1.5;
  odom.pose.pose.position.y = -0.5;
  odom.pose.pose.orientation.z = std::sin(M_PI / 4);  // yaw pi/2: facing +y
  odom.pose.pose.orientation.w = std::cos(M_PI / 4);
  odom.twist.twist.linear.x = 0.2;   // forward
  odom.twist.twist.linear.y = 0.05;  // left
  odom.twist.twist.angular.z = 0.3;
  asc_fish::FishState s;
  s.energy = 7.0;
  asc_fish::readOdometry(odom, &s);
  EXPECT_DOUBLE_EQ(s.pose.x, 1.5);
  EXPECT_DOUBLE_EQ(s.pose.y, -0.5);
  EXPECT_NEAR(s.pose.yaw, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.v_forward, 0.2);
  EXPECT_DOUBLE_EQ(s.v_lateral, 0.05);
  EXPECT_DOUBLE_EQ(s.yaw_rate, 0.3);
  EXPECT_NEAR(s.vx_world, -0.05, 1e-12);  // facing +y, left is -x
  EXPECT_NEAR(s.vy_world, 0.2, 1e-12);
  EXPECT_EQ(s.energy, 7.0) << "the rest of the state is kept";
}

TEST(FishStateMsgs, JointStatesAreReadByNameOrRefusedNamingWhatIsWrong) {
  sensor_msgs::JointState js;
  js.name = {"joint4", "joint2", "joint3", "joint1", "other"};
  js.position = {0.4, 0.2, 0.3, 0.1, 9.0};
  js.velocity = {4, 2, 3, 1, 9};
  asc_fish::FishState s;
  EXPECT_EQ(asc_fish::readJointState(js, &s), "");
  for (int j = 0; j < asc_fish::kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(s.q[j], 0.1 * (j + 1));
    EXPECT_DOUBLE_EQ(s.dq[j], j + 1.0);
    EXPECT_EQ(s.tau[j], 0.0) << "no efforts: zero torque";
  }
  js.effort = {1, 2};
  EXPECT_EQ(asc_fish::readJointState(js, &s), "has mismatched array sizes");
  js.effort.clear();
  js.name[2] = "joint9";
  s.q.setConstant(-1.0);
  EXPECT_EQ(asc_fish::readJointState(js, &s), "lacks joint3");
  EXPECT_EQ(s.q[0], -1.0) << "a refused message leaves the state as it was";
}

TEST(ObservationNoiseMsg, EveryFieldAndTheSeedCrossTheServiceUnchanged) {
  asc_fish::ObservationNoise n;
  n.position = 0.01;
  n.heading = 0.02;
  n.speed = 0.03;
  n.yaw_rate = 0.04;
  n.joint_angle = 0.05;
  n.joint_velocity = 0.06;
  asc_fish::SetObservationNoise::Request req;
  asc_fish::toRequest(n, 42, &req);
  EXPECT_EQ(req.seed, 42u);
  EXPECT_EQ(req.joint_velocity, 0.06);
  const asc_fish::ObservationNoise back = asc_fish::fromRequest(req);
  EXPECT_EQ(back.position, 0.01);
  EXPECT_EQ(back.heading, 0.02);
  EXPECT_EQ(back.speed, 0.03);
  EXPECT_EQ(back.yaw_rate, 0.04);
  EXPECT_EQ(back.joint_angle, 0.05);
  EXPECT_EQ(back.joint_velocity, 0.06);
}

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "sac_compensator_node_test"); }
