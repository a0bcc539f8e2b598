#pragma once
// mujoco_fish_sim: the FishSim core behind the ROS graph. It only translates: servo commands in,
// joint states, odometry, tf and /clock out. Two timing modes:
//  - paced: one control period per tick at a real-time factor (0 = as fast as it can);
//  - lockstep: it advances one control period only when the servo command stamped with the current
//    tick's time has arrived, so an episode through the graph is deterministic.
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include <asc_fish/JointCommand.h>
#include <asc_fish/ResetSim.h>
#include <asc_fish/SetWorld.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/power_meter_emulation.h"
#include "asc_fish/core/sim/world_params.h"

namespace asc_fish {

struct MujocoFishSimConfig {
  std::string model_path;
  double control_period = 0.02;
  bool lockstep = false;
  double real_time_factor = 1.0;  // paced mode only; 0 = as fast as possible
  bool publish_clock = false;     // true when /use_sim_time is set
  Pose2D start;
  double lockstep_resend = 1.0;   // wall s without a command before the state is sent again
  std::string world_frame = "world";
  std::string frame_prefix = "fish/";
  // The fish the simulator is (the rehearsal tank's): each servo's zero offset and the tank's walls.
  FishSimOptions sim_options;  // its control_period is control_period above
  // A power meter on the servo rail (fish/power_meter, sensor_msgs/BatteryState; docs/power_meter.md):
  // ~power_meter_rate Hz (0: none), ~rail_voltage V, ~power_meter_noise A (the current's std),
  // ~power_meter_seed.
  double power_meter_rate = 0.0;
  PowerMeterEmulation::Config power_meter;
};

class MujocoFishSimNode {
 public:
  MujocoFishSimNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~MujocoFishSimNode();
  // Runs the physics loop until ROS shuts down.
  void run();

  static MujocoFishSimConfig readConfig(const ros::NodeHandle& pnh);

 private:
  void onCommand(const JointCommand::ConstPtr& msg);
  bool onReset(ResetSim::Request& req, ResetSim::Response& res);
  bool onSetWorld(SetWorld::Request& req, SetWorld::Response& res);
  // Writes the world set for the next episode into the model (caller holds mutex_).
  void applyNextWorld();
  bool onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onStep(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // Publishes the current state stamped with the current tick's time (caller holds mutex_).
  void publishState();
  ros::Time tickStamp() const;
  void stepOnce();
  void publishRejected();

  ros::NodeHandle nh_, pnh_;
  MujocoFishSimConfig config_;
  FishSim sim_;
  // The model as loaded: every episode's world is written over a copy of it, as in Rollout.
  MjModelPtr nominal_model_;
  WorldParams next_world_;   // what set_world asked for; in force from the next reset
  int delay_ticks_ = 0;      // of the episode running
  std::deque<JointVector> in_flight_;  // commands sent but not yet acted on (delay_ticks_ > 0)
  ros::Publisher joint_pub_, odom_pub_, clock_pub_, rejected_pub_, energy_pub_;
  double last_energy_ = 0.0, last_energy_time_ = 0.0;  // for the power of the last tick
  // The emulated meter (power_meter_rate > 0) and the servo energy over all episodes it meters.
  std::optional<PowerMeterEmulation> meter_;
  ros::Publisher meter_pub_;
  double meter_energy_ = 0.0, meter_sim_energy_ = 0.0;
  void publishMeter(const ros::Time& stamp, double energy);
  ros::Subscriber command_sub_;
  ros::ServiceServer reset_srv_, pause_srv_, step_srv_, set_world_srv_;
  tf2_ros::TransformBroadcaster tf_;

  std::mutex mutex_;
  std::condition_variable command_cv_;
  JointVector command_ = JointVector::Zero();  // last good command; holds when none arrives
  std::optional<ros::Time> command_stamp_;     // stamp of the last good command
  ros::Time state_stamp_;                      // stamp of the last state published
  bool episode_start_ = true;  // the state to publish is the first of an episode (episode_marker.h)
  double time_origin_ = 1.0;  // ROS time of sim time 0: never zero (tf reads 0 as "latest"), monotonic over resets
  bool paused_ = false;
  int pending_steps_ = 0;
  uint64_t rejected_ = 0;
  uint64_t diverged_ = 0;
  std::atomic<bool> stop_{false};
};

}  // namespace asc_fish
