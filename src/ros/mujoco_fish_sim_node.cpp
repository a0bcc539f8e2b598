#include "asc_fish/ros/mujoco_fish_sim_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/UInt64.h>

#include <asc_fish/FishEnergy.h>

#include <cmath>
#include <sstream>
#include <limits>
#include <vector>

#include "asc_fish/core/servo/joint_command_parser.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/ros/episode_marker.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

// Pose of `child` in the frame of `parent` (both planar, in the world).
Pose2D relative(const Pose2D& parent, const Pose2D& child) {
  const double dx = child.x - parent.x, dy = child.y - parent.y;
  const double c = std::cos(parent.yaw), s = std::sin(parent.yaw);
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(child.yaw - parent.yaw, 2.0 * M_PI)};
}

// ~servo_zero_offsets: a list of four numbers (rad), or the same as text ("0.05 0 0 0", as a
// command line or a launch argument gives it); none: all zero.
JointVector readServoZeroOffsets(const ros::NodeHandle& pnh, const ParamReader& p) {
  const char* name = "servo_zero_offsets";
  JointVector out = JointVector::Zero();
  std::vector<double> v;
  std::string text;
  if (!pnh.hasParam(name)) return out;
  if (pnh.getParam(name, text)) {
    std::istringstream in(text);
    std::string word;
    while (in >> word) {
      std::size_t used = 0;
      try {
        v.push_back(std::stod(word, &used));
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size()) {
        p.reject(name, "= '" + text + "' must be four numbers (rad), one per servo");
        return out;
      }
    }
  } else if (!pnh.getParam(name, v)) {
    p.reject(name, "must be a list of four numbers (rad), one per servo");
    return out;
  }
  if (v.size() != static_cast<std::size_t>(kNumJoints)) {
    p.reject(name, "has " + std::to_string(v.size()) + " values: it needs four (rad), one per servo");
    return out;
  }
  for (int i = 0; i < kNumJoints; ++i) {
    if (!(std::abs(v[i]) <= kJointLimit)) {
      std::ostringstream why;
      why << "[" << i << "] (" << jointNames()[i] << ") = " << v[i] << " rad must be within +-" << kJointLimit;
      p.reject(name, why.str());
      return out;
    }
    out[i] = v[i];
  }
  return out;
}

}  // namespace

MujocoFishSimConfig MujocoFishSimNode::readConfig(const ros::NodeHandle& pnh) {
  ParamReader p(pnh);
  MujocoFishSimConfig c;
  c.model_path = p.get<std::string>("model_path", defaultModelPath());
  c.control_period = p.inRange("control_period", 0.02, 1e-4, 1.0);
  const std::string mode = p.get<std::string>("mode", "paced");
  if (mode != "paced" && mode != "lockstep") p.reject("mode", "= '" + mode + "' must be 'paced' or 'lockstep'");
  c.lockstep = mode == "lockstep";
  c.real_time_factor = p.inRange("real_time_factor", 1.0, 0.0, 1000.0);
  c.start.x = p.inRange("start_x", 0.0, -1e4, 1e4);
  c.start.y = p.inRange("start_y", 0.0, -1e4, 1e4);
  c.start.yaw = p.inRange("start_yaw", 0.0, -2.0 * M_PI, 2.0 * M_PI);
  c.lockstep_resend = p.inRange("lockstep_resend", 1.0, 0.01, 60.0);
  c.world_frame = p.get<std::string>("world_frame", "world");
  c.frame_prefix = p.get<std::string>("frame_prefix", "fish/");
  c.sim_options.servo_zero_offsets = readServoZeroOffsets(pnh, p);
  const std::string tank = p.get<std::string>("tank", "");
  if (!tank.empty()) {
    try {
      c.sim_options.walls = parseTankWalls(tank, "tank");
    } catch (const std::invalid_argument& e) {
      p.reject("tank", std::string("= '") + tank + "': " + e.what());
    }
  }
  c.power_meter_rate = p.inRange("power_meter_rate", 0.0, 0.0, 100000.0);
  c.power_meter.rate = c.power_meter_rate > 0.0 ? c.power_meter_rate : 1.0;
  c.power_meter.voltage = p.inRange("rail_voltage", 6.0, 1e-3, 1000.0);
  c.power_meter.noise = p.inRange("power_meter_noise", 0.0, 0.0, 100.0);
  c.power_meter.seed = static_cast<std::uint64_t>(p.intInRange("power_meter_seed", 1, 0, 2000000000));
  // In lockstep each tick's samples are published with it (the trainer and the compensator wait for
  // them): the meter samples a whole number of times per control period.
  const double per_tick = c.power_meter_rate * c.control_period;
  if (c.lockstep && c.power_meter_rate > 0.0 && std::abs(per_tick - std::round(per_tick)) > 1e-6 * per_tick) {
    p.reject("power_meter_rate", "= " + std::to_string(c.power_meter_rate) + " Hz: in lockstep it must be a whole " +
                                     "multiple of the control rate (1 / control_period = " +
                                     std::to_string(1.0 / c.control_period) + " Hz)");
  }
  bool use_sim_time = false;
  ros::param::get("/use_sim_time", use_sim_time);
  c.publish_clock = use_sim_time;
  if (c.lockstep && !c.publish_clock) {
    p.reject("mode", "= 'lockstep' needs /use_sim_time:=true (the simulator is then the clock)");
  }
  p.refuseIfAny();
  return c;
}

MujocoFishSimNode::MujocoFishSimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      config_(readConfig(pnh)),
      sim_(config_.model_path, [this] {
        FishSimOptions o = config_.sim_options;
        o.control_period = config_.control_period;
        return o;
      }()),
      nominal_model_(mj_copyModel(nullptr, sim_.model())) {
  if (!nominal_model_) throw ModelError("mujoco_fish_sim: cannot copy the model " + config_.model_path);
  next_world_ = worldParamsOf(*nominal_model_);
  sim_.reset(config_.start);
  if (config_.publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  // In lockstep the simulator waits for the controllers, not for listeners (the trainer, rosbag):
  // a listener on a loaded machine can fall many ticks behind, and a publisher drops what its
  // queue cannot hold. 1000 ticks (20 s of states) keeps every tick for it.
  constexpr int kStateQueue = 1000;
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("fish/joint_states", kStateQueue);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("fish/odom", kStateQueue);
  energy_pub_ = nh_.advertise<FishEnergy>("fish/energy", kStateQueue);
  if (config_.power_meter_rate > 0.0) {
    meter_.emplace(config_.power_meter);
    meter_pub_ = nh_.advertise<sensor_msgs::BatteryState>("fish/power_meter", kStateQueue);
    ROS_INFO("mujoco_fish_sim: power meter on fish/power_meter at %.1f Hz, rail %.2f V, current noise %.4f A",
             config_.power_meter_rate, config_.power_meter.voltage, config_.power_meter.noise);
  }
  rejected_pub_ = pnh_.advertise<std_msgs::UInt64>("rejected_commands", 1, true);
  publishRejected();
  command_sub_ = nh_.subscribe("fish/servo_command", 10, &MujocoFishSimNode::onCommand, this,
                               ros::TransportHints().tcpNoDelay());
  reset_srv_ = pnh_.advertiseService("reset", &MujocoFishSimNode::onReset, this);
  set_world_srv_ = pnh_.advertiseService("set_world", &MujocoFishSimNode::onSetWorld, this);
  pause_srv_ = pnh_.advertiseService("pause", &MujocoFishSimNode::onPause, this);
  step_srv_ = pnh_.advertiseService("step", &MujocoFishSimNode::onStep, this);
  ROS_INFO("mujoco_fish_sim: model %s, %s mode, control period %.4f s (%d substeps)%s",
           config_.model_path.c_str(), config_.lockstep ? "lockstep" : "paced", config_.control_period,
           sim_.substeps(), config_.publish_clock ? ", publishing /clock" : "");
  if (!config_.sim_options.servo_zero_offsets.isZero()) {
    ROS_INFO("mujoco_fish_sim: servo zero offsets %s rad", toText(config_.sim_options.servo_zero_offsets.transpose()).c_str());
  }
  if (config_.sim_options.walls) {
    ROS_INFO("mujoco_fish_sim: tank walls '%s' (x_min x_max y_min y_max, m) keep the nose in",
             toText(*config_.sim_options.walls).c_str());
  }
}

MujocoFishSimNode::~MujocoFishSimNode() { stop_ = true; }

void MujocoFishSimNode::publishRejected() {
  std_msgs::UInt64 msg;
  msg.data = rejected_;
  rejected_pub_.publish(msg);
}

void MujocoFishSimNode::onCommand(const JointCommand::ConstPtr& msg) {
  JointVector cmd;
  const auto fault = parseJointCommand(msg->name, msg->position, msg->header.stamp.toSec(), &cmd);
  std::lock_guard<std::mutex> lock(mutex_);
  if (config_.lockstep && !fault && command_stamp_ && msg->header.stamp < *command_stamp_) {
    return;  // a late answer to an earlier tick: the newer command stands
  }
  if (fault) {
    ++rejected_;
    publishRejected();
    ROS_ERROR_THROTTLE(1.0, "mujoco_fish_sim: rejected servo command (%s); %lu rejected so far",
                       rejectReasonName(*fault), static_cast<unsigned long>(rejected_));
    return;
  }
  command_ = cmd;
  command_stamp_ = msg->header.stamp;
  command_cv_.notify_all();
}

bool MujocoFishSimNode::onReset(ResetSim::Request& req, ResetSim::Response& res) {
  if (!std::isfinite(req.x) || !std::isfinite(req.y) || !std::isfinite(req.yaw)) {
    res.success = false;
    res.message = "start pose must be finite";
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  // Time stays monotonic over resets: the new episode starts one tick after the last.
  time_origin_ += sim_.time() + config_.control_period;
  applyNextWorld();
  sim_.reset(Pose2D{req.x, req.y, req.yaw});
  episode_start_ = true;
  command_ = JointVector::Zero();
  command_stamp_.reset();
  publishState();
  res.success = true;
  res.message = "reset";
  res.stamp = state_stamp_;
  return true;
}

bool MujocoFishSimNode::onSetWorld(SetWorld::Request& req, SetWorld::Response& res) {
  try {
    const WorldParams w = worldParamsWith(worldParamsOf(*nominal_model_), req.keys, req.values, req.command_delay_ticks);
    std::lock_guard<std::mutex> lock(mutex_);
    next_world_ = w;
  } catch (const std::invalid_argument& e) {
    res.success = false;
    res.message = e.what();
    return true;
  }
  res.success = true;
  res.message = req.keys.empty() && req.command_delay_ticks == 0 ? "the model's own world from the next reset"
                                                                 : "world set for the next reset";
  return true;
}

void MujocoFishSimNode::applyNextWorld() {
  // From the loaded model every time, as Rollout does, so one episode's world never leaks into the next.
  restoreWorldParams(*nominal_model_, sim_.mutableModel());
  applyWorldParams(next_world_, *nominal_model_, sim_.mutableModel());
  delay_ticks_ = next_world_.command_delay_ticks;
  in_flight_.clear();
}

bool MujocoFishSimNode::onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  paused_ = req.data;
  command_cv_.notify_all();
  res.success = true;
  res.message = paused_ ? "paused" : "running";
  return true;
}

bool MujocoFishSimNode::onStep(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!paused_) {
    res.success = false;
    res.message = "not paused: call ~pause first";
    return true;
  }
  ++pending_steps_;
  command_cv_.notify_all();
  res.success = true;
  res.message = "stepping one control period";
  return true;
}

ros::Time MujocoFishSimNode::tickStamp() const {
  if (config_.publish_clock) return ros::Time(time_origin_ + sim_.time());
  return ros::Time::now();
}

void MujocoFishSimNode::publishState() {
  const ros::Time stamp = tickStamp();
  state_stamp_ = stamp;
  if (config_.publish_clock) {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
  }
  const FishState s = sim_.observe();
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  // The first state of an episode is marked, so the controllers restart with it (episode_marker.h).
  if (episode_start_) js.header.frame_id = kEpisodeStartMarker;
  for (int i = 0; i < kNumJoints; ++i) {
    js.name.push_back(jointNames()[i]);
    js.position.push_back(s.q[i]);
    js.velocity.push_back(s.dq[i]);
    js.effort.push_back(s.tau[i]);
  }
  const std::string head = config_.frame_prefix + "head";
  const nav_msgs::Odometry odom = odometryOf(s, stamp, config_.world_frame, head);

  // tf: world -> fish/head -> fish/link1 -> ... -> fish/link4 (each link relative to the one before).
  const auto poses = sim_.linkPoses();
  std::vector<geometry_msgs::TransformStamped> tfs;
  for (int i = 0; i <= kNumJoints; ++i) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = i == 0 ? config_.world_frame : config_.frame_prefix + (i == 1 ? "head" : "link" + std::to_string(i - 1));
    t.child_frame_id = i == 0 ? head : config_.frame_prefix + "link" + std::to_string(i);
    const Pose2D p = i == 0 ? poses[0] : relative(poses[i - 1], poses[i]);
    t.transform.translation.x = p.x;
    t.transform.translation.y = p.y;
    t.transform.rotation = quaternionOfYaw(p.yaw);
    tfs.push_back(t);
  }
  tf_.sendTransform(tfs);
  FishEnergy energy;
  energy.header.stamp = stamp;
  energy.energy = s.energy;
  energy.power = s.time > last_energy_time_ ? (s.energy - last_energy_) / (s.time - last_energy_time_) : 0.0;
  last_energy_ = s.energy;
  last_energy_time_ = s.time;
  if (meter_) publishMeter(stamp, s.energy);
  // Joint states last: in lockstep the controllers answer it, and odometry must be there before.
  energy_pub_.publish(energy);
  odom_pub_.publish(odom);
  joint_pub_.publish(js);
}

void MujocoFishSimNode::publishMeter(const ros::Time& stamp, double energy) {
  // The episode's energy restarts at 0 on a reset; the rail's does not.
  meter_energy_ += energy >= meter_sim_energy_ ? energy - meter_sim_energy_ : energy;
  meter_sim_energy_ = energy;
  const double now = time_origin_ + sim_.time();
  std::vector<PowerMeterEmulation::Sample> samples;
  meter_->advance(now, meter_energy_, &samples);
  for (const PowerMeterEmulation::Sample& x : samples) {
    sensor_msgs::BatteryState b;
    // The time of the sample on the clock of the states: sim time, or (paced on wall time) this
    // state's stamp less how long ago in sim time the sample was.
    b.header.stamp = config_.publish_clock ? ros::Time(x.time) : stamp - ros::Duration(now - x.time);
    b.header.frame_id = config_.frame_prefix + "servo_rail";
    b.voltage = static_cast<float>(x.voltage);
    b.current = static_cast<float>(x.current);
    b.charge = b.capacity = b.design_capacity = b.percentage = std::numeric_limits<float>::quiet_NaN();
    b.power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_UNKNOWN;
    b.power_supply_health = sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_UNKNOWN;
    b.power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_UNKNOWN;
    b.present = true;
    meter_pub_.publish(b);
  }
}

void MujocoFishSimNode::stepOnce() {
  JointVector applied = command_;
  if (delay_ticks_ > 0) {
    // As Rollout: until the first command has travelled, the servos hold the episode's first one.
    if (in_flight_.empty()) in_flight_.assign(delay_ticks_, command_);
    in_flight_.push_back(command_);
    applied = in_flight_.front();
    in_flight_.pop_front();
  }
  const long contacts_before = sim_.wallContacts();
  const StepStatus st = sim_.step(applied);
  episode_start_ = false;
  if (sim_.wallContacts() != contacts_before) {
    const FishState s = sim_.observe();
    ROS_WARN_THROTTLE(2.0, "mujoco_fish_sim: the fish is at the tank's %s wall (nose at %.2f, %.2f)",
                      config_.sim_options.walls->nearestWall(Eigen::Vector2d(s.pose.x, s.pose.y)), s.pose.x,
                      s.pose.y);
  }
  if (!st.ok) {
    ++diverged_;
    ROS_ERROR_THROTTLE(1.0, "mujoco_fish_sim: simulation diverged (%s); reset to the start pose (%lu so far)",
                       st.message.c_str(), static_cast<unsigned long>(diverged_));
    time_origin_ += sim_.time() + config_.control_period;
    in_flight_.clear();
    sim_.reset(config_.start);
    episode_start_ = true;
    command_ = JointVector::Zero();
    command_stamp_.reset();
  }
}

void MujocoFishSimNode::run() {
  ros::AsyncSpinner spinner(2);
  spinner.start();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    publishState();
  }
  ros::WallTime next = ros::WallTime::now();
  const double half_tick = 0.5 * config_.control_period;
  while (ros::ok() && !stop_) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (paused_ && pending_steps_ == 0) {
      command_cv_.wait_for(lock, std::chrono::milliseconds(100));
      next = ros::WallTime::now();
      continue;
    }
    if (config_.lockstep) {
      // The command for this tick carries this tick's stamp (or a later one).
      auto arrived = [&] { return command_stamp_ && (*command_stamp_ - state_stamp_).toSec() > -half_tick; };
      if (!arrived()) {
        const bool got = command_cv_.wait_for(lock, std::chrono::duration<double>(config_.lockstep_resend),
                                              [&] { return arrived() || stop_ || !ros::ok() || paused_; });
        if (!got) {
          ROS_WARN_THROTTLE(5.0, "mujoco_fish_sim: lockstep: no servo command for t=%.3f; sending the state again",
                            state_stamp_.toSec());
          publishState();
        }
        continue;
      }
    }
    if (pending_steps_ > 0) --pending_steps_;
    stepOnce();
    publishState();
    lock.unlock();
    if (!config_.lockstep && config_.real_time_factor > 0.0) {
      next += ros::WallDuration(config_.control_period / config_.real_time_factor);
      const ros::WallTime now = ros::WallTime::now();
      if (next > now) {
        (next - now).sleep();
      } else if ((now - next).toSec() > 1.0) {
        next = now;  // far behind (paused, debugger): do not race to catch up
      }
    }
  }
  spinner.stop();
}

}  // namespace asc_fish
