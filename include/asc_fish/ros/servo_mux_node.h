#pragma once
// ServoMuxNode: the ROS face of ServoMux. Subscribes fish/cpg_command, fish/compensation (both
// asc_fish/JointCommand) and fish/estop (std_msgs/Bool); publishes fish/servo_command on the control
// tick and /diagnostics. The control tick is either each CPG command (trigger "cpg": the output is
// stamped with the command's stamp, what the lockstep simulator waits for) or a fixed-rate timer
// (trigger "timer"). With trigger "cpg", when CPG commands stop the node ticks on its own at the
// control rate (ServoMux::ownTickDue), so the servos ramp to the safe pose and commands keep
// coming. Every command is judged against ROS time by ServoMux's stamp rule (servo_mux.h): one
// stamped far from it, or behind the one held, is refused, counted on /diagnostics
// (rejected_cpg_stamp_ahead, ...) and marks no tick; /clock going back is the clock jump. All logic
// is in ServoMux.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <memory>
#include <optional>

#include "asc_fish/JointCommand.h"
#include "asc_fish/core/servo/servo_mux.h"

namespace asc_fish {

struct ServoMuxNodeParams {
  enum class Trigger { kCpg, kTimer };
  ServoMuxConfig mux;
  Trigger trigger = Trigger::kCpg;
  double rate = 50.0;                 // Hz, the control rate: trigger timer's ticks; trigger cpg: own ticks while the CPG is silent
  bool wait_for_compensation = false; // trigger cpg: hold the tick for the same-stamp compensation
  double compensation_wait = 0.02;    // s (wall clock), how long to hold it at most
  double diagnostics_period = 1.0;    // s (wall clock)
  bool start_estopped = false;        // the e-stop engaged from the start, until a false on fish/estop (a real fish in training)
};

// Reads and checks every parameter of the node from the private handle. On a problem, returns
// false with `error` naming the parameter and its value.
bool readServoMuxNodeParams(const ros::NodeHandle& pnh, ServoMuxNodeParams* params, std::string* error);

class ServoMuxNode {
 public:
  // Reads parameters (throws std::invalid_argument naming a bad one, before anything is
  // subscribed), then subscribes, advertises and starts the timers.
  ServoMuxNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  void run() { ros::spin(); }

 private:
  void init();
  void onCpg(const JointCommand::ConstPtr& msg);
  void onCompensation(const JointCommand::ConstPtr& msg);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  void onTimer(const ros::TimerEvent&);
  void onWatchdog(const ros::WallTimerEvent&);
  void onWaitExpired(const ros::WallTimerEvent&);
  void onDiagnostics(const ros::WallTimerEvent&);
  void tick(const ros::Time& stamp, bool own = false);
  void flushPending();
  void warnReject(const char* topic, RejectReason reason, double stamp, double clock);
  static double clock();  // ROS time (s), NaN before sim time has started

  ros::NodeHandle nh_, pnh_;
  ServoMuxNodeParams params_;
  std::unique_ptr<ServoMux> mux_;
  ros::Subscriber cpg_sub_, comp_sub_, estop_sub_;
  ros::Publisher cmd_pub_, diag_pub_;
  ros::Timer timer_;
  ros::WallTimer watchdog_timer_, wait_timer_, diag_timer_;
  JointCommand out_;
  std::optional<ros::Time> pending_;  // a CPG tick waiting for its compensation
  MuxMode last_mode_ = MuxMode::kSafePose;
  std::uint64_t wait_expired_ = 0;
  std::uint64_t episode_restarts_ = 0;
  ros::WallTime last_reject_warn_;
};

}  // namespace asc_fish
