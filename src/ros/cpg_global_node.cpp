#include "asc_fish/ros/cpg_global_node.h"

#include <asc_fish/JointCommand.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "asc_fish/core/cpg/evolution_strategy.h"
#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/ros/episode_marker.h"
#include "asc_fish/ros/file_wait.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

CpgParams paramsFromServer(const ros::NodeHandle& pnh) {
  CpgParams p;
  JointVector* fields[4] = {&p.amplitude, &p.frequency, &p.phase, &p.offset};
  for (int k = 0; k < 4; ++k) {
    const std::string key = CpgParams::kindName(static_cast<CpgParams::Kind>(k));
    std::vector<double> v;
    if (!pnh.getParam(key, v)) {
      throw std::invalid_argument("parameter ~" + key + " is missing or not a list of numbers (and ~params_file is not set)");
    }
    if (v.size() != static_cast<std::size_t>(kNumJoints)) {
      throw std::invalid_argument("parameter ~" + key + " has " + std::to_string(v.size()) +
                                  " entries, expected " + std::to_string(kNumJoints));
    }
    for (int j = 0; j < kNumJoints; ++j) (*fields[k])(j) = v[j];
  }
  p.validate();
  return p;
}

}  // namespace

CpgGlobalNode::Config CpgGlobalNode::readParameters(const ros::NodeHandle& pnh) {
  // ParamReader: a parameter of the wrong type (`_control_rate:=fast`) stops the node naming it,
  // instead of silently running at the default.
  const ParamReader r(pnh);
  Config c;
  const std::string file = r.get<std::string>("params_file", "");
  const std::string path_dir = r.get<std::string>("path_dir", "");
  const double file_wait = r.inRange("file_wait", 0.0, 0.0, 60.0);
  if (!file.empty() && !path_dir.empty()) r.fail("path_dir", "and ~params_file are both set: give one");
  if (!file.empty()) waitForFile(file, file_wait);
  if (!path_dir.empty()) waitForFile(path_dir + "/segments.yaml", file_wait);
  try {
    if (!path_dir.empty()) {
      try {
        const PathController pc = loadPathController(path_dir);
        for (const SegmentController& sc : pc.segments) {
          c.segment_params.push_back(sc.params);
          c.segment_waypoints.push_back(sc.waypoint);
        }
      } catch (const std::runtime_error& e) {
        r.fail("path_dir", "= '" + path_dir + "': " + e.what());
      }
      c.params = c.segment_params.front();
      c.params_source = path_dir + " (" + std::to_string(c.segment_params.size()) + " segments)";
    } else if (!file.empty() && isBearingFamilyFile(file)) {
      try {
        c.family = loadBearingFamily(file);
      } catch (const std::invalid_argument& e) {
        r.fail("params_file", "= '" + file + "' (a family file): " + e.what());
      }
      c.params = c.family->sets.front().params;
      c.params_source = file + " (a family of " + std::to_string(c.family->sets.size()) + " sets)";
    } else if (!file.empty()) {
      c.params = loadCpgParams(file);
      c.params_source = file;
    } else {
      c.params = paramsFromServer(pnh);
      c.params_source = "parameter server (" + pnh.getNamespace() + ")";
    }
  } catch (const CpgParamError& e) {
    throw std::invalid_argument(std::string("CPG parameters: ") + e.what());
  }

  c.control_rate = r.get<double>("control_rate", 50.0);
  if (!std::isfinite(c.control_rate) || c.control_rate <= 0.0 || c.control_rate > 1000.0) {
    r.fail("control_rate", "= " + toText(c.control_rate) + " must be in (0, 1000] Hz");
  }
  const std::string trigger = r.get<std::string>("trigger", "state");
  if (trigger == "state") c.trigger = Trigger::kState;
  else if (trigger == "timer") c.trigger = Trigger::kTimer;
  else r.fail("trigger", "= '" + trigger + "' must be 'state' or 'timer'");

  c.exploration_sigma = r.inRange("exploration_sigma", 0.05, 0.0, 1.0);
  c.exploration_seed = static_cast<std::uint64_t>(r.intInRange("exploration_seed", 1, 0, 2147483647));
  r.refuseIfAny();
  return c;
}

CpgGlobalNode::CpgGlobalNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), config_(readParameters(pnh)), cpg_(config_.params), base_(config_.params) {
  command_pub_ = nh_.advertise<JointCommand>("fish/cpg_command", 10);
  target_sub_ = nh_.subscribe("fish/target", 1, &CpgGlobalNode::onTarget, this);
  if (config_.family) odom_sub_ = nh_.subscribe("fish/odom", 10, &CpgGlobalNode::onOdom, this, ros::TransportHints().tcpNoDelay());
  set_srv_ = pnh_.advertiseService("set_params", &CpgGlobalNode::onSetParams, this);
  get_srv_ = pnh_.advertiseService("get_params", &CpgGlobalNode::onGetParams, this);
  explore_srv_ = pnh_.advertiseService("set_exploration", &CpgGlobalNode::onSetExploration, this);
  restart_srv_ = pnh_.advertiseService("restart", &CpgGlobalNode::onRestart, this);
  if (config_.trigger == Trigger::kState) {
    state_sub_ = nh_.subscribe("fish/joint_states", 10, &CpgGlobalNode::onJointState, this,
                               ros::TransportHints().tcpNoDelay());
  } else {
    timer_ = nh_.createTimer(ros::Duration(1.0 / config_.control_rate), &CpgGlobalNode::onTimer, this);
  }
  ROS_INFO("cpg_global: parameters from %s, trigger %s, control_rate %.1f Hz",
           config_.params_source.c_str(), config_.trigger == Trigger::kState ? "state" : "timer",
           config_.control_rate);
}

void CpgGlobalNode::tick(const ros::Time& stamp, bool episode_start) {
  // Checked first: a lockstep simulator sends a state again when no servo command came for it. That
  // must not restart (or advance) the CPG a second time, and it must be answered: the first answer
  // (or what followed from it) was lost, e.g. published before servo_mux had connected, and a
  // lockstep graph that drops the resend stalls for good. So the same command goes out again.
  if (have_stamp_ && stamp == last_stamp_) {
    ROS_WARN("cpg_global: the state at %.6f s came again (a lockstep resend): its command sent again", stamp.toSec());
    command_pub_.publish(last_command_);
    return;
  }
  bool restart = episode_start || restart_requested_;
  restart_requested_ = false;
  if (have_stamp_ && stamp < last_stamp_) {
    ROS_INFO_THROTTLE(1.0, "cpg_global: time went back (%.3f -> %.3f s): CPG restarted", last_stamp_.toSec(),
                      stamp.toSec());
    restart = true;
  }
  if (restart) {
    // A family's episode starts from its first set, as Rollout::run(family.sets[0]) does (the reset
    // state depends on the parameters); this tick's blend is set right after.
    if (config_.family) cpg_.setParams(config_.family->sets.front().params);
    cpg_.reset();
    have_stamp_ = false;
  }
  if (config_.family) applyFamily();
  if (have_stamp_) {
    double dt = (stamp - last_stamp_).toSec();
    const double period = 1.0 / config_.control_rate;
    if (std::abs(dt - period) < 1e-6) dt = period;  // nanosecond stamps: the nominal period exactly
    cpg_.step(dt);
  }
  last_stamp_ = stamp;
  have_stamp_ = true;

  JointCommand msg;
  msg.header.stamp = stamp;
  if (restart) msg.header.frame_id = kEpisodeStartMarker;
  const JointVector q = cpg_.output();
  for (int j = 0; j < kNumJoints; ++j) {
    msg.name.push_back(jointNames()[j]);
    msg.position.push_back(q(j));
  }
  command_pub_.publish(msg);
  last_command_ = msg;
}

void CpgGlobalNode::onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
  // The state only paces the CPG: its stamp must be usable, its values are not read.
  if (msg->header.stamp.isZero()) {
    ROS_WARN_THROTTLE(5.0, "cpg_global: %s without a stamp: ignored", state_sub_.getTopic().c_str());
    return;
  }
  if (config_.family && !odomFor(msg->header.stamp)) {
    if (pending_ && pending_->first == msg->header.stamp) return;  // sent again while its odometry is on the way
    if (pending_) {
      ROS_WARN_THROTTLE(1.0, "cpg_global: the odometry of tick %.3f never came; answered with the last pose",
                        pending_->first.toSec());
      tick(pending_->first, pending_->second);
    }
    pending_ = std::make_pair(msg->header.stamp, isEpisodeStart(msg->header));
    return;
  }
  tick(msg->header.stamp, isEpisodeStart(msg->header));
}

void CpgGlobalNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& p = msg->pose.pose.position;
  const auto& o = msg->pose.pose.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(o.x) || !std::isfinite(o.y) ||
      !std::isfinite(o.z) || !std::isfinite(o.w)) {
    ROS_WARN_THROTTLE(1.0, "cpg_global: non-finite %s dropped", odom_sub_.getTopic().c_str());
    return;
  }
  pose_ = {p.x, p.y, yawOf(o)};
  odom_stamp_ = msg->header.stamp;
  have_odom_ = true;
  if (pending_ && odomFor(pending_->first)) {
    const auto t = *pending_;
    pending_.reset();
    tick(t.first, t.second);
  }
}

bool CpgGlobalNode::odomFor(const ros::Time& stamp) const {
  // Of this tick: not older, and not from later than one period on (after time went back, the
  // previous episode's odometry is newer than every state of the next one).
  return have_odom_ && odom_stamp_ >= stamp && (odom_stamp_ - stamp).toSec() < 1.0 / config_.control_rate;
}

void CpgGlobalNode::applyFamily() {
  if (!have_target_ || !have_odom_) {
    base_ = config_.family->sets.front().params;
  } else {
    base_ = config_.family->at(headingError(pose_, Eigen::Vector2d(target_.x, target_.y)));
  }
  cpg_.setParams(base_);
}

void CpgGlobalNode::onTimer(const ros::TimerEvent& event) {
  (void)event;
  const ros::Time now = ros::Time::now();
  if (now.isZero()) return;  // sim time before the first /clock
  tick(now, false);
}

void CpgGlobalNode::onTarget(const geometry_msgs::PointStamped::ConstPtr& msg) {
  if (!std::isfinite(msg->point.x) || !std::isfinite(msg->point.y)) {
    ROS_WARN_THROTTLE(5.0, "cpg_global: %s (%f, %f) is not finite: ignored", target_sub_.getTopic().c_str(), msg->point.x, msg->point.y);
    return;
  }
  target_ = msg->point;
  have_target_ = true;
  const std::vector<Eigen::Vector2d>& w = config_.segment_waypoints;
  if (w.empty()) return;
  const Eigen::Vector2d t(msg->point.x, msg->point.y);
  double distance = 0.0;
  const int best = nearestWaypoint(w, t, &distance);
  if (distance > 1e-3) {
    ROS_WARN_THROTTLE(5.0, "cpg_global: %s (%.3f, %.3f) is no waypoint of the path; segment %d's CPG",
                      target_sub_.getTopic().c_str(), t.x(), t.y(), best);
  }
  if (best == segment_) return;
  // No reset: the oscillators keep their state and converge to the new segment's gait.
  segment_ = best;
  base_ = config_.segment_params[best];
  applyActive();
  ROS_INFO("cpg_global: segment %d's CPG parameters (waypoint %d in force)", best, best);
}

void CpgGlobalNode::applyActive() {
  if (!exploring_) {
    cpg_.setParams(base_);
    return;
  }
  const Eigen::VectorXd eps =
      EvolutionStrategy::perturbationNoise(config_.exploration_seed, 0, explorations_++, kNumCpgParams);
  cpg_.setParams(CpgParams::perturbed(base_, CpgVector(eps), config_.exploration_sigma));
}

bool CpgGlobalNode::onSetParams(SetCpgParams::Request& req, SetCpgParams::Response& res) {
  if (config_.family) {
    res.success = false;
    res.message = "refused: a family (~params_file " + config_.params_source + ") sets the parameters every tick";
    return true;
  }
  Eigen::VectorXd v(kNumCpgParams);
  for (int i = 0; i < kNumCpgParams; ++i) v(i) = req.params[i];
  try {
    base_ = CpgParams::fromVector(v);
  } catch (const CpgParamError& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN("cpg_global: set_params refused: %s", e.what());
    return true;
  }
  applyActive();
  res.success = true;
  res.message = exploring_ ? "parameters set (exploration on: perturbation redrawn)" : "parameters set";
  return true;
}

bool CpgGlobalNode::onRestart(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  restart_requested_ = true;
  res.success = true;
  res.message = "the CPG restarts from its reset state at the next tick";
  ROS_DEBUG("cpg_global: restart requested: the next tick restarts the CPG and marks an episode start");
  return true;
}

bool CpgGlobalNode::onGetParams(GetCpgParams::Request&, GetCpgParams::Response& res) {
  const CpgVector b = base_.toVector(), a = cpg_.params().toVector();
  for (int i = 0; i < kNumCpgParams; ++i) {
    res.params[i] = b(i);
    res.active[i] = a(i);
    res.names[i] = CpgParams::name(i);
  }
  res.exploration = exploring_;
  return true;
}

bool CpgGlobalNode::onSetExploration(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  if (config_.family) {
    res.success = false;
    res.message = "refused: a family sets the parameters every tick (no exploration)";
    return true;
  }
  exploring_ = req.data;
  applyActive();
  res.success = true;
  res.message = exploring_ ? "exploration on: sigma " + toText(config_.exploration_sigma) + ", draw " +
                                 std::to_string(explorations_ - 1)
                           : "exploration off";
  return true;
}

}  // namespace asc_fish
