#pragma once
// CpgGlobalNode: the global module on the ROS graph. It runs a core HopfCpg and publishes its output
// on fish/cpg_command (asc_fish/JointCommand, joint1..joint4), one message per control tick.
//
// Ticks (param ~trigger):
//   state (default)  every fish/joint_states message is a tick: the CPG is advanced by the time
//                    since the previous state's stamp and the command is published with the state's
//                    stamp. In lockstep the simulator waits for exactly this command, so the graph
//                    reproduces core Rollout tick for tick. The first state of an episode (marked
//                    by the simulator, episode_marker.h) or a stamp earlier than the previous one
//                    restarts the CPG from its reset state, as Rollout::run() does, and that tick's
//                    command carries the marker on to the compensator and the mux. A gap within
//                    1 us of 1 / ~control_rate is stepped as exactly that period: stamps are rounded
//                    to nanoseconds, and Rollout integrates the nominal period.
//   timer            a ros::Timer at ~control_rate on ROS time (sim time with /use_sim_time); the
//                    CPG advances by the time between timer events.
// With ~path_dir (a path results folder, train_path) it runs the CPG parameters of the waypoint in
// force: when fish/target becomes segment i's waypoint (the nearest), segment i's parameters are
// set without a restart, so the oscillators converge smoothly to the new gait (no jump for the mux).
// With ~params_file a family file (docs/formats.md "Family file", train_family) it runs the family:
// each tick's CPG parameters are the family's blend (BearingFamily::at) for the bearing from the
// fish/odom pose of the tick's stamp to fish/target, set before the CPG steps, as Rollout's
// cpg_params hook does (trigger state: a joint state is answered once odometry stamped within one
// period from its stamp is in; the simulator publishes odometry first; a state whose odometry never
// comes is answered with the last pose when the next state arrives). An episode start restarts the
// CPG from the family's first set, as Rollout::run does. Before any target the first (straight) set runs;
// set_params and set_exploration are refused (the family sets the parameters every tick).
// ~restart (std_srvs/Trigger): the next tick restarts the CPG from its reset state and its command
// carries the episode-start marker, as a simulator's episode start does. A real fish (or the tank)
// has no simulator to mark its episodes: the trainer calls it when one starts, so every episode
// starts from the same oscillator state as in process, not from where the last one (or a swim back)
// left the oscillators.
// Parameters are read and validated in readParameters() before anything is advertised; a bad one
// stops the node with a message naming it.
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/GetCpgParams.h"
#include "asc_fish/JointCommand.h"
#include "asc_fish/SetCpgParams.h"
#include "asc_fish/core/cpg/bearing_family.h"
#include "asc_fish/core/cpg/hopf_cpg.h"

namespace asc_fish {

class CpgGlobalNode {
 public:
  enum class Trigger { kState, kTimer };
  struct Config {
    CpgParams params;
    double control_rate = 50.0;      // Hz, (0, 1000]
    Trigger trigger = Trigger::kState;
    double exploration_sigma = 0.05;  // normalised units (fraction of each half range), [0, 1]
    std::uint64_t exploration_seed = 1;
    std::string params_source;        // for the log: the file or "parameter server"
    std::vector<CpgParams> segment_params;          // ~path_dir: one per waypoint (params = segment 0's)
    std::vector<Eigen::Vector2d> segment_waypoints;
    std::optional<BearingFamily> family;            // ~params_file a family file (params = its first set)
  };

  // Throws std::invalid_argument naming the bad parameter and value.
  static Config readParameters(const ros::NodeHandle& pnh);

  CpgGlobalNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

 private:
  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onTimer(const ros::TimerEvent& event);
  void onTarget(const geometry_msgs::PointStamped::ConstPtr& msg);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  // Family: the blend for the latest pose and target (the first set before a target).
  void applyFamily();
  // Family, trigger state: the odometry in is that of the tick at `stamp` (stamped in [stamp, stamp + 1 period)).
  bool odomFor(const ros::Time& stamp) const;
  bool onSetParams(SetCpgParams::Request& req, SetCpgParams::Response& res);
  bool onGetParams(GetCpgParams::Request& req, GetCpgParams::Response& res);
  bool onSetExploration(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onRestart(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // Advances the CPG to `stamp` (restarting it on an episode start or when time went back) and publishes.
  void tick(const ros::Time& stamp, bool episode_start);
  void applyActive();

  ros::NodeHandle nh_, pnh_;
  Config config_;
  HopfCpg cpg_;
  CpgParams base_;
  int segment_ = 0;
  bool exploring_ = false;
  std::uint64_t explorations_ = 0;
  ros::Time last_stamp_;
  bool have_stamp_ = false;
  bool restart_requested_ = false;  // ~restart: at the next new tick
  JointCommand last_command_;  // the answer to last_stamp_, sent again when that state comes again
  bool have_target_ = false;
  geometry_msgs::Point target_;
  bool have_odom_ = false;
  ros::Time odom_stamp_;
  Pose2D pose_;
  std::optional<std::pair<ros::Time, bool>> pending_;  // family, trigger state: a tick waiting for its odometry

  ros::Publisher command_pub_;
  ros::Subscriber state_sub_, target_sub_, odom_sub_;
  ros::Timer timer_;
  ros::ServiceServer set_srv_, get_srv_, explore_srv_, restart_srv_;
};

}  // namespace asc_fish
