// The nodes are the core: an episode through the ROS graph in lockstep (mujoco_fish_sim ->
// cpg_global -> sac_compensator -> servo_mux -> mujoco_fish_sim, graph_episode.launch) reproduces
// core Rollout::run() with the same CPG parameters, the same compensator policy (created here with
// a fixed seed, saved, loaded by both) and the same mux config, tick by tick.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <asc_fish/FilePath.h>
#include <asc_fish/JointCommand.h>
#include <asc_fish/ResetSim.h>
#include <asc_fish/SetCpgParams.h>
#include <asc_fish/SetObservationNoise.h>
#include <asc_fish/SetWorld.h>
#include <asc_fish/SetupLearner.h>
#include <std_srvs/SetBool.h>

#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/servo/servo_mux_config.h"
#include "asc_fish/core/learning/learner_config.h"
#include "asc_fish/core/sim/world_randomiser.h"
#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/training/learning_episode.h"

namespace asc_fish {
namespace {

constexpr int kTicks = 300;
constexpr double kPeriod = 0.02;
const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

CompensatorConfig policyConfig() {
  CompensatorConfig c;
  c.algorithm = "sac";
  c.obs_dim = kCompensatorObsDim;
  c.act_dim = kNumJoints;
  c.action_scale = 0.02;  // the launch file's k_l
  c.seed = 7;
  return c;
}

// A second gait: faster, with offsets (it turns), and a tail fast enough for the mux's rate limit
// (6 rad/s) to bind while it starts up.
CpgParams offsetGait() {
  CpgParams p;
  p.amplitude << 0.25, 0.3, 0.4, 0.55;
  p.frequency << 1.8, 1.8, 1.8, 1.8;
  p.phase << 0.3, 0.9, 0.7, 0.6;
  p.offset << 0.1, -0.05, 0.15, 0.2;
  p.validate();
  return p;
}

// One tick of the graph, as recorded from the topics.
struct GraphTick {
  Pose2D pose;
  JointVector q = JointVector::Zero();
  JointVector servo = JointVector::Zero();
  JointVector compensation = JointVector::Zero();
};

JointVector toJoints(const std::vector<std::string>& names, const std::vector<double>& values) {
  JointVector q = JointVector::Constant(std::nan(""));
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (names[i] == jointNames()[j]) q(j) = values[i];
    }
  }
  return q;
}

class Recorder {
 public:
  explicit Recorder(ros::NodeHandle& nh) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    odom_sub_ = nh.subscribe("/fish/odom", 1000, &Recorder::onOdom, this, hints);
    joint_sub_ = nh.subscribe("/fish/joint_states", 1000, &Recorder::onJoints, this, hints);
    servo_sub_ = nh.subscribe("/fish/servo_command", 1000, &Recorder::onServo, this, hints);
    comp_sub_ = nh.subscribe("/fish/compensation", 1000, &Recorder::onComp, this, hints);
  }
  bool connected() const {
    return odom_sub_.getNumPublishers() > 0 && joint_sub_.getNumPublishers() > 0 &&
           servo_sub_.getNumPublishers() > 0 && comp_sub_.getNumPublishers() > 0;
  }
  // Waits until a non-zero compensation has been seen: the compensator has its target and state.
  bool waitForCompensation(double seconds) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, std::chrono::duration<double>(seconds), [&] { return nonzero_compensation_; });
  }

  // Resets the sim and records kTicks ticks from the new episode's first state.
  bool runEpisode(std::vector<GraphTick>* ticks, ros::Time* start, const Pose2D& pose = Pose2D{}) {
    ResetSim srv;  // default start pose (0, 0, 0): task1's
    srv.request.x = pose.x;
    srv.request.y = pose.y;
    srv.request.yaw = pose.yaw;
    if (!ros::service::call("mujoco_fish_sim/reset", srv) || !srv.response.success) return false;
    *start = srv.response.stamp;
    std::unique_lock<std::mutex> l(m_);
    const auto key = [&](int k) { return start->toNSec() + static_cast<uint64_t>(k) * 20000000ull; };
    // Every message of the episode: they come over separate connections, in no fixed order.
    const auto complete = [&] {
      for (int k = 0; k <= kTicks; ++k) {
        if (!find(odom_, key(k)) || !find(joints_, key(k))) return false;
        if (k < kTicks && (!find(servo_, key(k)) || !find(comp_, key(k)))) return false;
      }
      return true;
    };
    const bool ok = cv_.wait_for(l, std::chrono::seconds(40), complete);
    if (!ok) {
      ADD_FAILURE() << "the episode from " << start->toSec() << " s did not complete in 40 s";
      return false;
    }
    ticks->assign(kTicks + 1, GraphTick{});
    for (int k = 0; k <= kTicks; ++k) {
      const nav_msgs::Odometry* o = find(odom_, key(k));
      const sensor_msgs::JointState* js = find(joints_, key(k));
      if (!o || !js) {
        ADD_FAILURE() << "no " << (o ? "joint state" : "odometry") << " for tick " << k;
        return false;
      }
      GraphTick& t = (*ticks)[k];
      t.pose = {o->pose.pose.position.x, o->pose.pose.position.y,
                2.0 * std::atan2(o->pose.pose.orientation.z, o->pose.pose.orientation.w)};
      t.q = toJoints(js->name, js->position);
      if (k < kTicks) {
        const JointCommand* s = find(servo_, key(k));
        const JointCommand* c = find(comp_, key(k));
        if (!s || !c) {
          ADD_FAILURE() << "no " << (s ? "compensation" : "servo command") << " for tick " << k;
          return false;
        }
        t.servo = toJoints(s->name, s->position);
        t.compensation = toJoints(c->name, c->position);
      }
    }
    return true;
  }

 private:
  // The message stamped within 1 us of `ns` (stamps are rounded to nanoseconds), else null.
  template <typename M>
  static const M* find(const std::map<uint64_t, M>& m, uint64_t ns) {
    const auto it = m.lower_bound(ns - 1000);
    return it != m.end() && it->first <= ns + 1000 ? &it->second : nullptr;
  }
  void onOdom(const nav_msgs::Odometry& msg) { store(odom_, msg.header.stamp, msg); }
  void onJoints(const sensor_msgs::JointState& msg) { store(joints_, msg.header.stamp, msg); }
  void onServo(const JointCommand& msg) { store(servo_, msg.header.stamp, msg); }
  void onComp(const JointCommand& msg) {
    std::lock_guard<std::mutex> l(m_);
    for (double v : msg.position) nonzero_compensation_ = nonzero_compensation_ || v != 0.0;
    comp_[msg.header.stamp.toNSec()] = msg;
    cv_.notify_all();
  }
  template <typename M>
  void store(std::map<uint64_t, M>& m, const ros::Time& stamp, const M& msg) {
    std::lock_guard<std::mutex> l(m_);
    m[stamp.toNSec()] = msg;  // a lockstep resend of a state overwrites it with the same content
    cv_.notify_all();
  }

  std::mutex m_;
  std::condition_variable cv_;
  std::map<uint64_t, nav_msgs::Odometry> odom_;
  std::map<uint64_t, sensor_msgs::JointState> joints_;
  std::map<uint64_t, JointCommand> servo_, comp_;
  bool nonzero_compensation_ = false;
  // Last, so they are destroyed first: shutting a subscriber down waits for its running callback.
  ros::Subscriber odom_sub_, joint_sub_, servo_sub_, comp_sub_;
};

struct InProcess {
  RolloutResult result;
  std::vector<JointVector> compensation;
};

InProcess runInProcess(const CpgParams& params, Compensator* policy, const EpisodeWorld* world = nullptr) {
  TaskSpec task = loadTaskSpec(kConfig + "task1.yaml");
  task.time_limit = kTicks * kPeriod;
  const FishSim sim(defaultModelPath(), FishSimOptions{kPeriod});
  Rollout rollout(sim, task, HopfCpg::Options{}, loadServoMuxConfig(kConfig + "servo_mux.yaml"));
  InProcess out;
  Rollout::Options o;
  o.record_trajectory = true;
  o.world = world;
  if (policy) {
    o.compensator = [policy](const FishState& s, const Eigen::Vector2d& target, const JointVector& u_g) {
      const Eigen::VectorXd a = policy->act(compensatorObservation(s, target, u_g), true);
      return JointVector(a);
    };
  }
  o.on_tick = [&out](const RolloutTick& t) { out.compensation.push_back(t.compensation); };
  out.result = rollout.run(params, o);
  return out;
}

struct Agreement {
  double pose = 0.0;   // max |dx|, |dy| (m)
  double yaw = 0.0;    // max |dyaw| (rad)
  double q = 0.0;      // max joint angle difference (rad)
  double servo = 0.0;  // max servo command difference (rad)
  double compensation = 0.0;
};

// With a servo delay of d ticks the mux's output of tick k (what the graph publishes) is what the
// servos act on at tick k + d (what the in-process trajectory records).
Agreement compare(const std::vector<GraphTick>& graph, const InProcess& core, int delay = 0) {
  Agreement a;
  const auto& traj = core.result.trajectory;
  EXPECT_EQ(traj.size(), graph.size());
  EXPECT_EQ(core.compensation.size(), static_cast<std::size_t>(kTicks));
  for (std::size_t k = 0; k < graph.size() && k < traj.size(); ++k) {
    const FishState& s = traj[k].state;
    a.pose = std::max({a.pose, std::abs(graph[k].pose.x - s.pose.x), std::abs(graph[k].pose.y - s.pose.y)});
    a.yaw = std::max(a.yaw, std::abs(std::remainder(graph[k].pose.yaw - s.pose.yaw, 2.0 * M_PI)));
    a.q = std::max(a.q, (graph[k].q - s.q).cwiseAbs().maxCoeff());
    if (k + delay < static_cast<std::size_t>(kTicks) && k + delay < traj.size()) {
      a.servo = std::max(a.servo, (graph[k].servo - traj[k + delay].command).cwiseAbs().maxCoeff());
    }
    if (k < static_cast<std::size_t>(kTicks) && k < core.compensation.size()) {
      a.compensation = std::max(a.compensation, (graph[k].compensation - core.compensation[k]).cwiseAbs().maxCoeff());
    }
  }
  std::printf("graph vs in-process over %d ticks: |dx|,|dy| <= %.3g m, |dyaw| <= %.3g rad, |dq| <= %.3g rad, "
              "|d servo| <= %.3g rad, |d compensation| <= %.3g rad\n",
              kTicks, a.pose, a.yaw, a.q, a.servo, a.compensation);
  return a;
}

void expectAgreement(const Agreement& a) {
  EXPECT_LT(a.pose, 1e-9);
  EXPECT_LT(a.yaw, 1e-9);
  EXPECT_LT(a.q, 1e-9);
  EXPECT_LT(a.servo, 1e-9);
  EXPECT_LT(a.compensation, 1e-9);
}

// What the graph trainer does before a randomised episode: the world to the simulator, the
// observation noise to the compensator; the start offset goes with the reset.
bool setWorld(const EpisodeWorld& w) {
  SetWorld world;
  for (const std::string& key : worldParamKeys()) {
    world.request.keys.push_back(key);
    world.request.values.push_back(worldParam(w.params, key));
  }
  world.request.command_delay_ticks = w.params.command_delay_ticks;
  SetObservationNoise noise;
  noise.request.position = w.noise.position;
  noise.request.heading = w.noise.heading;
  noise.request.speed = w.noise.speed;
  noise.request.yaw_rate = w.noise.yaw_rate;
  noise.request.joint_angle = w.noise.joint_angle;
  noise.request.joint_velocity = w.noise.joint_velocity;
  noise.request.seed = w.noise_seed;
  if (!ros::service::call("mujoco_fish_sim/set_world", world) || !world.response.success) {
    ADD_FAILURE() << "set_world: " << world.response.message;
    return false;
  }
  if (!ros::service::call("sac_compensator/set_observation_noise", noise) || !noise.response.success) {
    ADD_FAILURE() << "set_observation_noise: " << noise.response.message;
    return false;
  }
  return true;
}

bool setCpgParams(const CpgParams& p) {
  SetCpgParams srv;
  const CpgVector v = p.toVector();
  for (int i = 0; i < kNumCpgParams; ++i) srv.request.params[i] = v(i);
  return ros::service::call("cpg_global/set_params", srv) && srv.response.success;
}

TEST(GraphMatchesInProcess, EpisodesThroughTheGraphEqualRollout) {
  ros::NodeHandle nh;
  Recorder rec(nh);
  for (const char* s : {"mujoco_fish_sim/reset", "cpg_global/set_params", "sac_compensator/load_policy"}) {
    ASSERT_TRUE(ros::service::waitForService(s, ros::Duration(30.0))) << s;
  }
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!rec.connected() && ros::WallTime::now() < end) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(rec.connected());

  // The policy: a freshly initialised SAC with a fixed seed, loaded by the node from the file.
  const std::string policy_path = "/tmp/graph_matches_inproc_" + std::to_string(getpid()) + ".bin";
  auto policy = makeCompensator(policyConfig());
  policy->save(policy_path);
  FilePath load;
  load.request.path = policy_path;
  ASSERT_TRUE(ros::service::call("sac_compensator/load_policy", load));
  ASSERT_TRUE(load.response.success) << load.response.message;
  auto loaded = makeCompensator(policyConfig());
  loaded->load(policy_path);  // in process, from the same file
  std::remove(policy_path.c_str());
  // The target is latched by a rostopic process that may come up last: wait until it is in use.
  ASSERT_TRUE(rec.waitForCompensation(30.0)) << "no non-zero compensation: is /fish/target published?";

  const CpgParams hand = loadCpgParams(kConfig + "cpg_hand_gait.yaml");
  const CpgParams offset = offsetGait();

  // Episode 1: the hand gait (the launch file's parameters; set again to be explicit).
  ASSERT_TRUE(setCpgParams(hand));
  std::vector<GraphTick> g1, g2, g3;
  ros::Time s1, s2, s3;
  ASSERT_TRUE(rec.runEpisode(&g1, &s1));
  const InProcess c1 = runInProcess(hand, loaded.get());
  expectAgreement(compare(g1, c1));

  // Episode 2: another gait, after the first (the nodes must restart, not continue).
  ASSERT_TRUE(setCpgParams(offset));
  ASSERT_TRUE(rec.runEpisode(&g2, &s2));
  const InProcess c2 = runInProcess(offset, loaded.get());
  expectAgreement(compare(g2, c2));

  // Episode 3: the hand gait again reproduces episode 1 exactly, although sim time moved on.
  ASSERT_TRUE(setCpgParams(hand));
  ASSERT_TRUE(rec.runEpisode(&g3, &s3));
  EXPECT_GT(s3, s2);
  EXPECT_GT(s2, s1);
  for (int k = 0; k <= kTicks; ++k) {
    EXPECT_EQ(g3[k].pose.x, g1[k].pose.x) << "tick " << k;
    EXPECT_EQ(g3[k].q, g1[k].q) << "tick " << k;
  }

  // Not trivially equal: the fish swam, the compensation acted and changed the episode, the mux's
  // first tick is the safe pose, and the two gaits differ.
  EXPECT_GT(g1.back().pose.x, 0.1) << "the hand gait swims forward";
  double max_comp = 0.0;
  for (int k = 0; k < kTicks; ++k) max_comp = std::max(max_comp, g1[k].compensation.cwiseAbs().maxCoeff());
  EXPECT_GT(max_comp, 1e-3) << "the policy's mean action is not zero";
  EXPECT_LE(max_comp, 0.02 + 1e-12) << "within k_l";
  const InProcess open_loop = runInProcess(hand, nullptr);
  EXPECT_GT(std::abs(open_loop.result.trajectory.back().state.pose.y - g1.back().pose.y) +
                std::abs(open_loop.result.trajectory.back().state.pose.x - g1.back().pose.x),
            1e-4)
      << "the compensation changed the trajectory";
  EXPECT_EQ(g1[0].servo, JointVector::Zero());
  EXPECT_GT((g2.back().q - g1.back().q).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(std::abs(g2.back().pose.yaw - g1.back().pose.yaw), 0.01) << "the offsets turn the fish";

  // Episode 4: a randomised world (config/randomisation.yaml: fluid, K_p, masses, a current, a start
  // offset, observation noise, a servo delay) through the graph equals Rollout in the same world.
  const FishSim model(defaultModelPath());
  const WorldRandomiser randomiser(loadRandomisationConfig(defaultRandomisationConfigPath()),
                                   worldParamsOf(*model.model()));
  EpisodeWorld world = randomiser.draw(11, 3);
  world.params.command_delay_ticks = 2;  // whatever the draw, the delay path is exercised
  ASSERT_FALSE(world.noise.isZero());
  ASSERT_GT(std::hypot(world.params.wind[0], world.params.wind[1]), 0.0);
  ASSERT_TRUE(setWorld(world));
  std::vector<GraphTick> g4, g5;
  ros::Time s4, s5;
  ASSERT_TRUE(rec.runEpisode(&g4, &s4, world.start_offset));  // task 1 starts at (0, 0, 0)
  const InProcess c4 = runInProcess(hand, loaded.get(), &world);
  expectAgreement(compare(g4, c4, world.params.command_delay_ticks));
  EXPECT_GT(std::abs(g4.back().pose.y - g1.back().pose.y), 1e-3) << "the world changed the episode";

  // Episode 5: the nominal world and no noise again give episode 1 back exactly.
  ASSERT_TRUE(setWorld(nominalWorld(worldParamsOf(*model.model()))));
  ASSERT_TRUE(rec.runEpisode(&g5, &s5));
  for (int k = 0; k <= kTicks; ++k) {
    EXPECT_EQ(g5[k].pose.x, g1[k].pose.x) << "tick " << k;
    EXPECT_EQ(g5[k].q, g1[k].q) << "tick " << k;
  }
}

TEST(GraphMatchesInProcess, BadWorldsAreRefusedNamingTheKey) {
  ASSERT_TRUE(ros::service::waitForService("mujoco_fish_sim/set_world", ros::Duration(30.0)));
  SetWorld w;
  w.request.keys = {"kp"};
  w.request.values = {-1.0};
  ASSERT_TRUE(ros::service::call("mujoco_fish_sim/set_world", w));
  EXPECT_FALSE(w.response.success);
  EXPECT_NE(w.response.message.find("kp"), std::string::npos) << w.response.message;
  w.request.keys = {"fin.kutta"};
  w.request.values = {1.0};
  ASSERT_TRUE(ros::service::call("mujoco_fish_sim/set_world", w));
  EXPECT_FALSE(w.response.success);
  EXPECT_NE(w.response.message.find("'fin.kutta'"), std::string::npos) << w.response.message;
  SetObservationNoise n;
  n.request.heading = -0.1;
  ASSERT_TRUE(ros::service::call("sac_compensator/set_observation_noise", n));
  EXPECT_FALSE(n.response.success);
  EXPECT_NE(n.response.message.find("heading"), std::string::npos) << n.response.message;
  // Refused requests leave the world in force as it was: the nominal one, set at the end of the
  // other test or never changed.
  w.request.keys.clear();
  w.request.values.clear();
  ASSERT_TRUE(ros::service::call("mujoco_fish_sim/set_world", w));
  EXPECT_TRUE(w.response.success) << w.response.message;
}

// The learner a file holds, built with the file's own config.
std::unique_ptr<Compensator> learnerOf(const std::string& path) {
  auto c = makeCompensator(readLearnerConfig(path).value());
  c->loadLearner(path);
  return c;
}

bool setSwitch(const char* service, bool on) {
  std_srvs::SetBool srv;
  srv.request.data = on;
  return ros::service::call(service, srv) && srv.response.success;
}

// A compensator episode through the graph stores in the node's learner what the in-process learner
// (core LearningEpisode, as InprocBackend trains) stores for the same episode from the same learner
// file: observations, actions, rewards, next observations and the terminal flag, transition by
// transition, and as many updates. The learner is task 1's shipped one (config/train_track_prior.yaml:
// track observation, mirror, course prior and its pull, course_weight, initial_log_std), with
// update_after and batch_size small so that gradient steps interleave with the actions from the
// first episode on. Task 1 with a reach radius of 3.7 m ends the first episode at x ~ 0.3 m as
// reached (a terminal transition); the second runs on to its time limit (truncated).
TEST(GraphMatchesInProcess, LearningEpisodesStoreWhatInProcessStores) {
  for (const char* s : {"sac_compensator/setup_learner", "sac_compensator/save_learner"}) {
    ASSERT_TRUE(ros::service::waitForService(s, ros::Duration(30.0))) << s;
  }
  ros::NodeHandle nh;
  Recorder rec(nh);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!rec.connected() && ros::WallTime::now() < end) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(rec.connected());

  CompensatorConfig config = learnerConfig(loadTrainConfig(kConfig + "train_track_prior.yaml"));
  ASSERT_EQ(config.observation, "track");
  ASSERT_FALSE(config.mirror.empty());
  ASSERT_FALSE(config.prior.empty());
  config.update_after = 64;
  config.batch_size = 32;
  TaskSpec reach = loadTaskSpec(kConfig + "task1.yaml");
  reach.reach_radius = 3.7;
  reach.time_limit = kTicks * kPeriod;
  TaskSpec truncated = reach;
  truncated.reach_radius = 0.1;

  const std::string pid = std::to_string(getpid());
  const std::string start_path = "/tmp/graph_matches_inproc_learner_" + pid + ".bin";
  const std::string graph_path = "/tmp/graph_matches_inproc_learnt_" + pid + ".bin";
  makeCompensator(config)->saveLearner(start_path);
  const CpgParams hand = loadCpgParams(kConfig + "cpg_hand_gait.yaml");
  ASSERT_TRUE(setCpgParams(hand));
  ASSERT_TRUE(setSwitch("sac_compensator/set_active", true));

  // In process: the same learner file, the same two episodes.
  const auto inproc = makeCompensator(config);
  inproc->loadLearner(start_path);
  const FishSim sim(defaultModelPath(), FishSimOptions{kPeriod});
  std::vector<long> inproc_sizes;
  for (const TaskSpec& task : {reach, truncated}) {
    Rollout rollout(sim, task, HopfCpg::Options{}, loadServoMuxConfig(kConfig + "servo_mux.yaml"));
    Rollout::Options o;
    LearningEpisode learning(*inproc, rollout, 1);
    learning.attach(&o);
    rollout.run(hand, o);
    inproc_sizes.push_back(inproc->bufferSize());
  }

  // Through the graph: the trainer's calls (TrainerNode::loadLearner, SerialBackend's switches).
  std::string learner = start_path;
  std::vector<long> graph_sizes;
  for (const TaskSpec& task : {reach, truncated}) {
    ASSERT_TRUE(setSwitch("sac_compensator/set_learning", false));
    SetupLearner setup;
    setup.request.path = learner;
    setup.request.task = taskSpecToYaml(task);
    setup.request.updates_per_tick = 1;
    ASSERT_TRUE(ros::service::call("sac_compensator/setup_learner", setup));
    ASSERT_TRUE(setup.response.success) << setup.response.message;
    ASSERT_TRUE(setSwitch("sac_compensator/set_learning", true));
    std::vector<GraphTick> ticks;
    ros::Time start;
    ASSERT_TRUE(rec.runEpisode(&ticks, &start));
    ASSERT_TRUE(setSwitch("sac_compensator/set_learning", false));
    FilePath save;
    save.request.path = graph_path;
    ASSERT_TRUE(ros::service::call("sac_compensator/save_learner", save));
    ASSERT_TRUE(save.response.success) << save.response.message;
    learner = graph_path;  // the next episode goes on from it, as a trainer's phase does
    graph_sizes.push_back(learnerOf(graph_path)->bufferSize());
  }
  const std::optional<CompensatorConfig> graph_config = readLearnerConfig(graph_path);
  ASSERT_TRUE(graph_config.has_value());
  EXPECT_EQ(compensatorConfigDifference(*graph_config, config), "") << "the node learnt with the file's config";
  const auto graph = learnerOf(graph_path);
  std::remove(start_path.c_str());
  std::remove(graph_path.c_str());

  EXPECT_EQ(graph_sizes, inproc_sizes) << "transitions stored after each episode";
  EXPECT_EQ(graph->updates(), inproc->updates());
  const std::vector<StoredTransition> a = graph->storedTransitions(), b = inproc->storedTransitions();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 64u) << "updates ran during the episodes";
  double obs = 0.0, action = 0.0, reward = 0.0, next = 0.0;
  int terminal = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    obs = std::max(obs, (a[i].obs - b[i].obs).cwiseAbs().maxCoeff());
    action = std::max(action, (a[i].action - b[i].action).cwiseAbs().maxCoeff());
    next = std::max(next, (a[i].next_obs - b[i].next_obs).cwiseAbs().maxCoeff());
    reward = std::max(reward, std::abs(a[i].reward - b[i].reward));
    EXPECT_EQ(a[i].done, b[i].done) << "transition " << i;
    terminal += b[i].done;
  }
  std::printf("learning through the graph vs in process: %zu transitions (%ld + %ld), %ld updates; "
              "|d obs| <= %.3g, |d action| <= %.3g rad, |d reward| <= %.3g, |d next obs| <= %.3g\n",
              a.size(), inproc_sizes[0], inproc_sizes[1] - inproc_sizes[0], inproc->updates(), obs, action, reward,
              next);
  EXPECT_EQ(terminal, 1) << "the first episode ends reached (terminal), the second truncated";
  EXPECT_TRUE(b[static_cast<std::size_t>(inproc_sizes[0]) - 1].done);
  EXPECT_LT(obs, 1e-6);
  EXPECT_LT(action, 1e-6 * config.action_scale);
  EXPECT_LT(reward, 1e-6);
  EXPECT_LT(next, 1e-6);
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // the agreement lines reach the log even on a crash
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_matches_inproc_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
