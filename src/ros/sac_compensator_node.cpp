#include "asc_fish/ros/sac_compensator_node.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/learning/learner_config.h"
#include "asc_fish/core/episode/graph_episode_feed.h"
#include "asc_fish/core/episode/reward.h"
#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/ros/episode_marker.h"
#include "asc_fish/ros/file_wait.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/observation_noise_msg.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {

namespace {

bool finite(double v) { return std::isfinite(v); }

// The node's own bound on K_l beyond the core's: the paper's range is 0.01-0.03 rad; beyond 0.1 rad
// the compensation is no longer small next to the CPG and the servos' rate budget (the reason for
// K_l) is gone. (The core allows more, for the SAC-alone baseline in process.)
constexpr double kMaxKl = 0.1;
bool withinNodeBound(double k_l) { return k_l > 0.0 && k_l <= kMaxKl; }

}  // namespace

SacCompensatorNode::Params SacCompensatorNode::readParams(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  constexpr double kMax = std::numeric_limits<double>::max();
  Params p;
  CompensatorConfig& c = p.compensator;
  c.act_dim = kNumJoints;
  // Empty: the policy file's (its obs_dim names it), else heading. Checked in the constructor, where
  // the file has been waited for.
  c.observation = r.get<std::string>("observation", "");
  bool observation_known = true;
  if (!c.observation.empty()) {
    try {
      c.obs_dim = observationDim(c.observation);
    } catch (const std::invalid_argument& e) {
      r.reject("observation", std::string("is refused: ") + e.what());
      observation_known = false;
    }
  }
  c.algorithm = r.get<std::string>("algorithm", c.algorithm);
  p.k_l_given = pnh.hasParam("k_l");
  c.action_scale = r.get<double>("k_l", c.action_scale);
  c.hidden_sizes = r.get<std::vector<int>>("hidden_sizes", c.hidden_sizes);
  c.lr = r.get<double>("lr", c.lr);
  c.batch_size = r.get<int>("batch_size", c.batch_size);
  c.gamma = r.get<double>("gamma", c.gamma);
  c.tau = r.get<double>("tau", c.tau);
  c.buffer_capacity = r.get<int>("buffer_capacity", static_cast<int>(c.buffer_capacity));
  c.update_after = r.get<int>("update_after", static_cast<int>(c.update_after));
  c.initial_alpha = r.get<double>("initial_alpha", c.initial_alpha);
  c.target_entropy = r.get<double>("target_entropy", c.target_entropy);
  if (pnh.hasParam("initial_log_std")) c.initial_log_std = r.get<double>("initial_log_std", 0.0);
  c.exploration_noise = r.get<double>("exploration_noise", c.exploration_noise);
  c.exploration_correlation = r.get<double>("exploration_correlation", c.exploration_correlation);
  c.course_weight = r.get<double>("course_weight", c.course_weight);
  c.seed = static_cast<std::uint64_t>(r.intInRange("seed", static_cast<int>(c.seed), 0, 2000000000));
  // The core checks its config (CompensatorConfig::validate); the node names the parameter.
  try {
    CompensatorConfig checked = c;
    // A refused observation is named already: the other fields are checked with the default one.
    if (checked.observation.empty() || !observation_known) checked.observation = "heading";
    checked.obs_dim = observationDim(checked.observation);
    checked.validate();
  } catch (const ConfigFieldError& e) {
    r.reject(e.field() == "action_scale" ? "k_l" : e.field(), std::string("is refused: ") + e.what());
  }
  if (c.action_scale > kMaxKl) r.reject("k_l", "= " + toText(c.action_scale) + " is invalid: must be in (0, 0.1] rad");

  p.policy_file = r.get<std::string>("policy_file", p.policy_file);
  p.path_dir = r.get<std::string>("path_dir", p.path_dir);
  if (!p.path_dir.empty() && !p.policy_file.empty()) {
    r.reject("path_dir", "= " + p.path_dir + ": give ~path_dir (a path's segment policies) or ~policy_file, not both");
  }
  p.file_wait = r.inRange("file_wait", p.file_wait, 0.0, 60.0);
  p.input_timeout = r.inRange("input_timeout", p.input_timeout, 1e-6, 10.0);
  p.deterministic = r.get<bool>("deterministic", p.deterministic);
  p.learning = r.get<bool>("learning", p.learning);
  if (p.learning && !p.path_dir.empty()) r.reject("learning", "= true: a path's segment policies (~path_dir) do not learn");
  p.active = r.get<bool>("active", p.active);
  p.wait_for_state = r.get<bool>("wait_for_state", p.wait_for_state);
  p.updates_per_tick = r.intInRange("updates_per_tick", p.updates_per_tick, 0, 64);
  p.v_cap = r.inRange("v_cap", p.v_cap, 1e-9, kMax);
  p.reward_beta = r.inRange("reward_beta", p.reward_beta, 0.0, kMax);
  p.power_meter = r.get<bool>("power_meter", p.power_meter);
  p.power_timeout = r.inRange("power_timeout", p.power_timeout, 1e-3, 10.0);
  r.refuseIfAny();
  return p;
}

SacCompensatorNode::SacCompensatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : params_(readParams(pnh)) {
  if (!params_.policy_file.empty()) waitForFile(params_.policy_file, params_.file_wait);
  CompensatorConfig& c = params_.compensator;
  if (!params_.policy_file.empty()) {
    // The mirror and prior are the policy's own (its file holds them), never parameters of the node.
    try {
      const PolicyFileContents f = readPolicyFile(params_.policy_file);
      if (c.observation.empty()) c.observation = observationForDim(f.obs_dim);
      // (A file of another observation is refused by load() below, naming the sizes.)
      if (f.obs_dim == observationDim(c.observation)) {
        c.mirror = f.mirror;
        c.prior = f.prior;
      }
      // Without ~k_l the policy runs at the scale it was trained at (task 2's shipped 0.1 rad);
      // the node's bound still holds.
      if (!params_.k_l_given) {
        if (!withinNodeBound(f.action_scale)) {
          throw std::invalid_argument("its action scale " + toText(f.action_scale) +
                                      " rad is beyond the node's (0, 0.1] rad");
        }
        c.action_scale = f.action_scale;
      }
    } catch (const std::exception& e) {
      throw std::invalid_argument("parameter ~policy_file = " + params_.policy_file + " cannot be loaded: " + e.what());
    }
  }
  if (c.observation.empty()) c.observation = "heading";
  c.obs_dim = observationDim(c.observation);
  compensator_ = makeCompensator(c);
  observer_ = CompensatorObserver("course");
  if (!params_.policy_file.empty()) {
    try {
      compensator_->load(params_.policy_file);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument("parameter ~policy_file = " + params_.policy_file +
                                  " cannot be loaded: " + e.what());
    }
    ROS_INFO("sac_compensator: loaded policy %s", params_.policy_file.c_str());
  }
  if (!params_.path_dir.empty()) {
    waitForFile(params_.path_dir + "/segments.yaml", params_.file_wait);
    try {
      const PathController c = loadPathController(params_.path_dir);
      for (const SegmentController& sc : c.segments) {
        segment_policies_.push_back(sc.policy_file.empty() ? nullptr : loadPolicyCompensator(sc.policy_file));
        segment_waypoints_.push_back(sc.waypoint);
      }
    } catch (const std::exception& e) {
      throw std::invalid_argument("parameter ~path_dir = " + params_.path_dir + ": " + e.what());
    }
    ROS_INFO("sac_compensator: path %s, %zu segment policies", params_.path_dir.c_str(), segment_policies_.size());
  }
  learning_ = params_.learning;
  active_ = params_.active;
  updates_per_tick_ = params_.updates_per_tick;
  compensation_pub_ = nh.advertise<asc_fish::JointCommand>("fish/compensation", 10);
  odom_sub_ = nh.subscribe("fish/odom", 10, &SacCompensatorNode::onOdom, this);
  joints_sub_ = nh.subscribe("fish/joint_states", 10, &SacCompensatorNode::onJointStates, this);
  energy_sub_ = nh.subscribe("fish/energy", 10, &SacCompensatorNode::onEnergy, this);
  if (params_.power_meter) {
    meter_.emplace(params_.power_timeout);
    power_sub_ = nh.subscribe("fish/power_meter", 100, &SacCompensatorNode::onPowerMeter, this);
    ROS_INFO("sac_compensator: the reward's power is the servo rail's, from fish/power_meter");
  }
  target_sub_ = nh.subscribe("fish/target", 1, &SacCompensatorNode::onTarget, this);
  cpg_sub_ = nh.subscribe("fish/cpg_command", 10, &SacCompensatorNode::onCpgCommand, this);
  set_learning_srv_ = pnh.advertiseService("set_learning", &SacCompensatorNode::onSetLearning, this);
  set_active_srv_ = pnh.advertiseService("set_active", &SacCompensatorNode::onSetActive, this);
  load_srv_ = pnh.advertiseService("load_policy", &SacCompensatorNode::onLoadPolicy, this);
  save_srv_ = pnh.advertiseService("save_policy", &SacCompensatorNode::onSavePolicy, this);
  load_learner_srv_ = pnh.advertiseService("load_learner", &SacCompensatorNode::onLoadLearner, this);
  save_learner_srv_ = pnh.advertiseService("save_learner", &SacCompensatorNode::onSaveLearner, this);
  setup_learner_srv_ = pnh.advertiseService("setup_learner", &SacCompensatorNode::onSetupLearner, this);
  set_noise_srv_ = pnh.advertiseService("set_observation_noise", &SacCompensatorNode::onSetObservationNoise, this);
  ROS_INFO("sac_compensator: %s, %s observation, k_l %.4f rad, hidden %s, learning %s, %s",
           params_.compensator.algorithm.c_str(), params_.compensator.observation.c_str(), params_.compensator.action_scale,
           toText(params_.compensator.hidden_sizes).c_str(), learning_ ? "on" : "off",
           active_ ? "active" : "inactive (zero output)");
}

void SacCompensatorNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& p = msg->pose.pose.position;
  const auto& o = msg->pose.pose.orientation;
  const auto& v = msg->twist.twist.linear;
  const double wz = msg->twist.twist.angular.z;
  if (!finite(p.x) || !finite(p.y) || !finite(o.x) || !finite(o.y) || !finite(o.z) ||
      !finite(o.w) || !finite(v.x) || !finite(v.y) || !finite(wz)) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: non-finite %s dropped", odom_sub_.getTopic().c_str());
    return;
  }
  readOdometry(*msg, &state_);
  odom_stamp_ = msg->header.stamp;
  have_odom_ = true;
  answerPendingIfStateArrived();
}

void SacCompensatorNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg) {
  FishState read = state_;
  const std::string problem = readJointState(*msg, &read);
  if (!problem.empty()) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: %s %s; dropped", joints_sub_.getTopic().c_str(), problem.c_str());
    return;
  }
  if (!read.q.allFinite() || !read.dq.allFinite() || !read.tau.allFinite()) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: non-finite %s dropped", joints_sub_.getTopic().c_str());
    return;
  }
  state_.q = read.q;
  state_.dq = read.dq;
  state_.tau = read.tau;
  joints_stamp_ = msg->header.stamp;
  have_joints_ = true;
  answerPendingIfStateArrived();
}

void SacCompensatorNode::onEnergy(const FishEnergy::ConstPtr& msg) {
  if (!finite(msg->power)) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: non-finite %s dropped", energy_sub_.getTopic().c_str());
    return;
  }
  if (!have_energy_ && !meter_) ROS_INFO("sac_compensator: %s is published: the reward uses each tick's mean power", energy_sub_.getTopic().c_str());
  have_energy_ = true;
  energy_stamp_ = msg->header.stamp;
  tick_power_ = msg->power;
  tick_energy_ = msg->energy;
  answerPendingIfStateArrived();
}

void SacCompensatorNode::onPowerMeter(const sensor_msgs::BatteryState::ConstPtr& msg) {
  const std::string why = meter_->add(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg->voltage, msg->current);
  if (!why.empty()) ROS_WARN_THROTTLE(1.0, "sac_compensator: a fish/power_meter sample is refused: %s", why.c_str());
  // A tick needs the samples since the previous tick: a second back is plenty.
  meter_->forgetBefore(meter_->newest() - 1000000000 - static_cast<std::int64_t>(params_.power_timeout * 1e9));
  answerPendingIfStateArrived();
}

void SacCompensatorNode::onTarget(const geometry_msgs::PointStamped::ConstPtr& msg) {
  if (!finite(msg->point.x) || !finite(msg->point.y)) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: non-finite %s dropped", target_sub_.getTopic().c_str());
    return;
  }
  target_ = Eigen::Vector2d(msg->point.x, msg->point.y);
  have_target_ = true;
  // A new goal starts a new episode: no transition across it. With a trainer's task the episode's
  // own start (the marker, or ~set_learning on a real fish) does that, and a waypoint reached is no
  // end of the chain (as in process).
  if (!learning_task_) have_previous_ = false;
  if (segment_waypoints_.empty()) return;
  double distance = 0.0;
  const int best = nearestWaypoint(segment_waypoints_, target_, &distance);
  if (distance > 1e-3) {
    ROS_WARN_THROTTLE(5.0, "sac_compensator: %s (%.3f, %.3f) is no waypoint of the path; segment %d's policy",
                      target_sub_.getTopic().c_str(), target_.x(), target_.y(), best);
  }
  if (best != segment_) {
    ROS_INFO("sac_compensator: segment %d's policy (waypoint %d in force)", best, best);
    fade_pending_ = true;
  }
  segment_ = best;
}

Compensator* SacCompensatorNode::acting() {
  return segment_policies_.empty() ? compensator_.get() : segment_policies_[segment_].get();
}

bool SacCompensatorNode::fresh(const ros::Time& tick, const ros::Time& stamp) const {
  return std::abs((tick - stamp).toSec()) <= params_.input_timeout;
}

void SacCompensatorNode::answerPendingIfStateArrived() {
  if (!pending_) return;
  const ros::Time t = pending_->header.stamp;
  if (!have_odom_ || !have_joints_ || odom_stamp_ < t || joints_stamp_ < t) return;
  if (have_energy_ && energy_stamp_ < t) return;  // the simulator publishes it: wait for it too
  // A live meter (its newest sample within power_timeout) is waited for too: the simulator's
  // publishes the samples up to a tick with it.
  if (meter_ && !meter_->empty()) {
    const std::int64_t tick = static_cast<std::int64_t>(t.toNSec()), newest = meter_->newest();
    if (newest < tick && newest >= tick - static_cast<std::int64_t>(params_.power_timeout * 1e9)) return;
  }
  const auto msg = pending_;
  pending_.reset();
  answer(msg);
}

void SacCompensatorNode::onCpgCommand(const asc_fish::JointCommand::ConstPtr& msg) {
  // A tick's CPG command again: cpg_global answering a lockstep resend of a state whose servo command
  // was lost. Its compensation goes out again as it was; answering anew would step the course
  // filter (and learn) twice in one tick.
  if (pending_ && pending_->header.stamp == msg->header.stamp) return;  // still waiting for its state
  if (have_last_out_ && last_out_.header.stamp == msg->header.stamp) {
    compensation_pub_.publish(last_out_);
    return;
  }
  if (pending_) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: the state of tick %.3f never came; answered with what there is",
                      pending_->header.stamp.toSec());
    const auto old = pending_;
    pending_.reset();
    answer(old);
  }
  if (params_.wait_for_state) {
    pending_ = msg;
    answerPendingIfStateArrived();
    return;
  }
  answer(msg);
}

void SacCompensatorNode::answer(const asc_fish::JointCommand::ConstPtr& msg) {
  // No transition spans two episodes.
  if (isEpisodeStart(msg->header)) {
    seen_marker_ = true;
    have_previous_ = false;
    episode_.reset();
    observer_.reset();
    noise_ = next_noise_;
    noise_rng_ = Rng(next_noise_seed_);
  }
  const JointVector zero = JointVector::Zero();
  JointVector cmd;
  std::array<bool, kNumJoints> seen{};
  bool valid = msg->name.size() == msg->position.size();
  for (std::size_t i = 0; valid && i < msg->name.size(); ++i) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (msg->name[i] == jointNames()[j]) {
        cmd[j] = msg->position[i];
        seen[j] = true;
      }
    }
  }
  for (int j = 0; j < kNumJoints; ++j) valid = valid && seen[j];
  valid = valid && cmd.allFinite();
  if (!valid) {
    ROS_WARN_THROTTLE(1.0, "sac_compensator: %s must name joint1..joint4 with "
                           "finite positions; compensating with zero", cpg_sub_.getTopic().c_str());
    have_previous_ = false;
    publish(msg->header, zero);
    return;
  }
  if (!active_ || !acting()) {
    // Switched off (the trainer's open-loop episodes), or a path segment trained as the CPG alone:
    // zero, and nothing learnt from them.
    have_previous_ = false;
    publish(msg->header, zero);
    return;
  }
  const ros::Time tick = msg->header.stamp;
  if (!have_odom_ || !have_joints_ || !have_target_ || !fresh(tick, odom_stamp_) ||
      !fresh(tick, joints_stamp_)) {
    // The names as resolved (inside a namespace /NS/fish/...), built only when the line is printed.
    ROS_WARN_THROTTLE(2.0, "sac_compensator: %s; compensating with zero",
                      (!have_target_ ? "no " + target_sub_.getTopic() + " yet"
                       : !have_odom_ || !fresh(tick, odom_stamp_) ? odom_sub_.getTopic() + " missing or stale"
                                                                  : joints_sub_.getTopic() + " missing or stale")
                          .c_str());
    have_previous_ = false;
    publish(msg->header, zero);
    return;
  }
  state_.time = tick.toSec();
  try {
    // The policy sees the noisy state; the reward below is of the true one (as in process).
    const FishState seen = noise_.isZero() ? state_ : noisyObservation(state_, noise_, &noise_rng_);
    // One course observer for every policy (the filter runs on every tick of the episode); a
    // heading or steer policy reads its part of it (observationFromCourse).
    const Eigen::VectorXd full = observer_(seen, target_, cmd);
    Compensator* policy = acting();
    const Eigen::VectorXd obs = observationFromCourse(full, policy->config().obs_dim);
    // The transition that ends at this tick is stored and learnt from before the policy acts on it,
    // as in process (LearningEpisode: on_tick, then the next tick's act).
    if (learning_ && learnFromTick(msg->header, obs)) {
      publish(msg->header, zero);  // the episode is over: the trainer stops the fish
      return;
    }
    const Eigen::VectorXd action = policy->act(obs, learning_ ? false : params_.deterministic);
    if (learning_) {
      previous_tick_ = tick;
      previous_obs_ = obs;
      previous_action_ = action;
      have_previous_ = true;
    }
    publish(msg->header, action);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(1.0, "sac_compensator: %s; compensating with zero", e.what());
    have_previous_ = false;
    publish(msg->header, zero);
  }
}

bool SacCompensatorNode::learnFromTick(const std_msgs::Header& header, const Eigen::VectorXd& obs) {
  const ros::Time tick = header.stamp;
  const CompensatorConfig& c = compensator_->config();
  // With ~power_meter the rail's mean power over the tick; a tick the meter cannot give is not learnt.
  std::optional<double> metered;
  if (meter_ && have_previous_) {
    const auto from = static_cast<std::int64_t>(previous_tick_.toNSec()), to = static_cast<std::int64_t>(tick.toNSec());
    const PowerMeter::Energy e = meter_->energy(from, to);
    if (e.known && to > from) metered = e.joules / (tick - previous_tick_).toSec();
    else ROS_WARN_THROTTLE(1.0, "sac_compensator: no transition learnt: fish/power_meter: %s", e.why.c_str());
    meter_->forgetBefore(from);
  }
  const bool known = !meter_ || metered.has_value();
  if (!learning_task_) {
    // No trainer's task: the reward of ~v_cap and ~reward_beta, no end of episode of its own.
    if (have_previous_ && known) {
      // The tick's mean power from the simulator's energy integral, as in process; without
      // fish/energy (a real fish) the power at this instant from the joint states; with
      // ~power_meter the rail's.
      const double power = metered ? *metered : have_energy_ && energy_stamp_ == tick ? tick_power_ : servoPower(state_);
      const double reward = courseShapedReward(
          compensatorReward(state_, target_, params_.v_cap, params_.reward_beta, power), obs, c.course_weight);
      compensator_->observe(previous_obs_, previous_action_, reward, obs, false);
      for (int k = 0; k < updates_per_tick_; ++k) compensator_->update();
    }
    return false;
  }
  // The trainer's task scores the true state (the policy saw the noisy one), its energy the
  // simulator's integral when fish/energy is published (as the trainer's GraphEpisode).
  FishState s = state_;
  const bool measured = meter_ || (have_energy_ && energy_stamp_ == tick);
  if (meter_ && metered && !isEpisodeStart(header)) metered_energy_ += *metered * (tick - previous_tick_).toSec();
  s.energy = meter_ ? metered_energy_ : measured ? tick_energy_ : 0.0;
  if (!episode_ && !isEpisodeStart(header) && seen_marker_) {
    // A simulator marks its episodes' starts: a tick before the next one (the last ticks of an
    // episode already over, while learning was switched on) belongs to no episode. Nothing is
    // stored, nor drawn from the learner's stream.
    have_previous_ = false;
    return true;
  }
  if (!episode_ || isEpisodeStart(header)) {
    episode_ = std::make_unique<GraphEpisode>(
        *learning_task_, measured ? GraphEpisode::Energy::kMeasured : GraphEpisode::Energy::kFromEfforts);
    episode_start_ = tick;
    metered_energy_ = 0.0;
    s.energy = meter_ ? 0.0 : s.energy;
    s.time = 0.0;
    episode_->begin(s);
    have_previous_ = false;
    return false;
  }
  if (episode_->done()) {
    have_previous_ = false;
    return true;
  }
  s.time = secondsBetween(static_cast<std::int64_t>(tick.toNSec()), static_cast<std::int64_t>(episode_start_.toNSec()));
  if (!episode_->add(s)) return false;  // a tick stamped no later than the last one: not scored
  const TaskStep& step = episode_->lastStep();
  if (have_previous_ && known) {
    const double reward = courseShapedReward(step.reward.reward, obs, c.course_weight);
    // Reaching the target or diverging ends the episode (no bootstrap); the time limit truncates it.
    const bool terminal = step.done && step.reason != DoneReason::kTimeLimit;
    compensator_->observe(previous_obs_, previous_action_, reward, obs, terminal);
  }
  for (int k = 0; k < updates_per_tick_; ++k) compensator_->update();
  have_previous_ = false;
  return episode_->done();
}

bool SacCompensatorNode::onSetObservationNoise(asc_fish::SetObservationNoise::Request& req,
                                               asc_fish::SetObservationNoise::Response& res) {
  const ObservationNoise n = fromRequest(req);
  try {
    n.validate();
  } catch (const std::invalid_argument& e) {
    res.success = false;
    res.message = e.what();
    return true;
  }
  next_noise_ = n;
  next_noise_seed_ = req.seed;
  res.success = true;
  res.message = n.isZero() ? "no observation noise from the next episode" : "observation noise from the next episode";
  return true;
}

void SacCompensatorNode::publish(const std_msgs::Header& header, const JointVector& action) {
  asc_fish::JointCommand out;
  out.header.stamp = header.stamp;
  out.header.frame_id = header.frame_id;
  const double k = params_.compensator.action_scale;
  // A switch of segment fades the new output in from the compensation in force (switchFade), as
  // Rollout does from a start state; a new episode starts without one.
  JointVector u = action;
  if (isEpisodeStart(header)) fade_pending_ = fading_ = false;
  if (fade_pending_) {
    fade_offset_ = last_published_ - action;
    fade_start_ = header.stamp;
    fade_pending_ = false;
    fading_ = true;
  }
  if (fading_) {
    const double since = (header.stamp - fade_start_).toSec();
    if (since >= kSwitchFadeSeconds || since < 0.0) fading_ = false;
    else u = switchFade(action, fade_offset_, since);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    out.name.push_back(jointNames()[j]);
    // The learner already bounds its output; the clamp keeps the contract whatever it returns.
    last_published_[j] = std::min(k, std::max(-k, u[j]));
    out.position.push_back(last_published_[j]);
  }
  compensation_pub_.publish(out);
  last_out_ = out;
  have_last_out_ = true;
}

bool SacCompensatorNode::onSetLearning(std_srvs::SetBool::Request& req,
                                       std_srvs::SetBool::Response& res) {
  learning_ = req.data;
  have_previous_ = false;
  episode_.reset();
  res.success = true;
  res.message = std::string("learning ") + (learning_ ? "on" : "off") + ", " +
                std::to_string(compensator_->bufferSize()) + " transitions stored, " +
                std::to_string(compensator_->updates()) + " updates so far";
  ROS_INFO("sac_compensator: %s", res.message.c_str());
  return true;
}

bool SacCompensatorNode::onSetActive(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  active_ = req.data;
  have_previous_ = false;
  episode_.reset();
  res.success = true;
  res.message = active_ ? "active: the policy compensates" : "inactive: zero compensation, no learning";
  ROS_INFO("sac_compensator: %s", res.message.c_str());
  return true;
}

bool SacCompensatorNode::fileService(const char* what, const std::string& path, asc_fish::FilePath::Response& res,
                                     const std::function<void(const std::string&)>& action) {
  try {
    action(path);
    res.success = true;
    res.message = std::string(what) + " " + path;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  ROS_INFO("sac_compensator: %s: %s", what, res.message.c_str());
  return true;
}

bool SacCompensatorNode::onLoadPolicy(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res) {
  return fileService("loaded", req.path, res, [this](const std::string& p) {
    loadPolicyOfItsObservation(p);
    have_previous_ = false;
  });
}

void SacCompensatorNode::loadPolicyOfItsObservation(const std::string& path) {
  // A policy file names its observation by its obs_dim, and a trainer in process may push one of
  // another observation than this node started with (train.launch task:=task1 trains "track"):
  // acting, the node takes the file's. Learning, it refuses: its buffer holds its own observation.
  // The same for the file's mirror and prior (CompensatorConfig::mirror, ::prior), and for its
  // action scale when ~k_l was not given.
  const PolicyFileContents f = readPolicyFile(path);
  CompensatorConfig& c = params_.compensator;
  const double scale = params_.k_l_given || !withinNodeBound(f.action_scale) ? c.action_scale : f.action_scale;
  if (f.obs_dim == c.obs_dim && f.mirror == c.mirror && f.prior == c.prior && scale == c.action_scale) {
    compensator_->load(path);  // refuses a file of another scale, naming both
    return;
  }
  const std::string observation = observationForDim(f.obs_dim);
  if (learning_) {
    throw std::runtime_error("policy file " + path + " has the " + observation + " observation" +
                             (f.mirror.empty() ? "" : " and a mirror") + (f.prior.empty() ? "" : " and a prior") +
                             (scale == c.action_scale ? "" : " and k_l " + toText(f.action_scale)) +
                             "; this node learns with " + c.observation + (c.mirror.empty() ? "" : " and a mirror") +
                             (c.prior.empty() ? "" : " and a prior") +
                             (scale == c.action_scale ? "" : " and k_l " + toText(c.action_scale)));
  }
  CompensatorConfig next = c;
  next.observation = observation;
  next.obs_dim = f.obs_dim;
  next.mirror = f.mirror;
  next.prior = f.prior;
  next.action_scale = scale;
  std::unique_ptr<Compensator> other = makeCompensator(next);
  other->load(path);  // a file that does not fit leaves the node as it was
  compensator_ = std::move(other);
  c = next;
  ROS_INFO("sac_compensator: the %s observation, k_l %.4f rad, of %s", observation.c_str(), scale, path.c_str());
}

bool SacCompensatorNode::onSavePolicy(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res) {
  return fileService("saved", req.path, res, [this](const std::string& p) { compensator_->save(p); });
}

bool SacCompensatorNode::onLoadLearner(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res) {
  return fileService("loaded learner", req.path, res, [this](const std::string& p) {
    loadLearnerOfItsConfig(p);
    have_previous_ = false;
  });
}

void SacCompensatorNode::loadLearnerOfItsConfig(const std::string& path) {
  if (!segment_policies_.empty()) throw std::runtime_error("a path's segment policies (~path_dir) do not learn");
  CompensatorConfig& c = params_.compensator;
  const CompensatorConfig next = adoptedLearnerConfig(c, readLearnerConfig(path), learning_, path);
  if (compensatorConfigDifference(next, c).empty()) {
    compensator_->loadLearner(path);
    return;
  }
  std::unique_ptr<Compensator> other = makeCompensator(next);
  other->loadLearner(path);  // a file that does not fit leaves the node as it was
  compensator_ = std::move(other);
  c = next;
  ROS_INFO("sac_compensator: the learner of %s: %s", path.c_str(), describeCompensatorConfig(c).c_str());
}

bool SacCompensatorNode::onSetupLearner(asc_fish::SetupLearner::Request& req, asc_fish::SetupLearner::Response& res) {
  res.success = false;
  try {
    if (req.updates_per_tick < 0 || req.updates_per_tick > 100) {
      throw std::invalid_argument("updates_per_tick = " + std::to_string(req.updates_per_tick) + " must be in [0, 100]");
    }
    const TaskSpec task = taskSpecFromYaml(YAML::Load(req.task), "the task of setup_learner");
    loadLearnerOfItsConfig(req.path);
    learning_task_ = task;
    updates_per_tick_ = req.updates_per_tick;
    have_previous_ = false;
    episode_.reset();
    res.success = true;
    res.message = "learner " + req.path + " (" + describeCompensatorConfig(compensator_->config()) + "), task " +
                  task.name + ", " + std::to_string(updates_per_tick_) + " updates per tick, " +
                  std::to_string(compensator_->bufferSize()) + " transitions stored";
  } catch (const std::exception& e) {
    res.message = e.what();
  }
  ROS_INFO("sac_compensator: setup_learner: %s", res.message.c_str());
  return true;
}

bool SacCompensatorNode::onSaveLearner(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res) {
  return fileService("saved learner", req.path, res, [this](const std::string& p) { compensator_->saveLearner(p); });
}

}  // namespace asc_fish
