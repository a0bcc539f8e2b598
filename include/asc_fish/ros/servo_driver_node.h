#pragma once
// ServoDriverNode: drives the fish's servos through a Pololu Maestro on a serial port. Subscribes
// fish/servo_command (asc_fish/JointCommand) and fish/estop (std_msgs/Bool); publishes
// fish/joint_states (sensor_msgs/JointState: what the board reports) and /diagnostics.
// Defence in depth: the command goes through a ServoMux again (limits, rate limit, watchdog, e-stop;
// no compensation input), then the calibration's pulse clamp, then the board's own speed limit.
// One steady timer does all the I/O; a port that fails is closed and reopened with backoff.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>

#include <memory>
#include <optional>
#include <string>

#include "asc_fish/JointCommand.h"
#include "asc_fish/core/servo/servo_calibration.h"
#include "asc_fish/core/servo/servo_mux.h"
#include "asc_fish/ros/serial_port.h"

namespace asc_fish {

struct ServoDriverParams {
  std::string port = "/dev/ttyACM0";
  int baud = 115200;
  double rate = 50.0;             // Hz: targets written and positions read each tick
  ServoMuxConfig guard;           // limits, rate limit, command watchdog (cpg_timeout), safe pose
  ServoCalibration::Channels calibration{};
  double reply_timeout = 0.05;    // s, for each read and write on the port
  double reconnect_min = 0.2;     // s, first retry delay; doubles up to reconnect_max
  double reconnect_max = 5.0;
  bool board_speed_limit = true;  // also send Set Speed from max_speed at connect
  int board_acceleration = 0;     // Set Acceleration at connect (0: unlimited)
  double errors_period = 1.0;     // s between Get Errors queries
  double diagnostics_period = 1.0;
};

bool readServoDriverParams(const ros::NodeHandle& pnh, ServoDriverParams* params, std::string* error);

class ServoDriverNode {
 public:
  // Reads parameters (throws std::invalid_argument naming a bad one, before anything is
  // subscribed), then subscribes, advertises and starts the I/O timer.
  ServoDriverNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  // Parks the servos (park()) when the node shuts down with the board connected.
  ~ServoDriverNode();
  void run() { ros::spin(); }

 private:
  void init();
  void onCommand(const JointCommand::ConstPtr& msg);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  void onTick(const ros::SteadyTimerEvent&);
  void onSimTick(const ros::TimerEvent&);
  void onDiagnostics(const ros::WallTimerEvent&);
  bool connect(std::string* error);
  void disconnect(const std::string& why);
  bool exchange(const ros::Time& now, std::string* error);  // one tick of I/O
  // False on an I/O failure; `plausible` says whether every reply lies in the calibrated range.
  bool readPositions(JointVector* q, bool* plausible, std::string* error);
  std::chrono::milliseconds replyTimeout() const;
  // The board's own speed limit set to the rated speed, then the safe pose as the target: the board
  // ramps there by itself after this process has gone, never jumping.
  void park();

  ros::NodeHandle nh_, pnh_;
  ServoDriverParams params_;
  std::unique_ptr<ServoMux> guard_;
  std::unique_ptr<ServoCalibration> calibration_;
  SerialPort port_;
  ros::Subscriber cmd_sub_, estop_sub_;
  ros::Publisher state_pub_, diag_pub_;
  ros::SteadyTimer tick_timer_;
  ros::Timer sim_tick_timer_;  // instead of tick_timer_ on sim time
  ros::Time last_sim_tick_;
  ros::WallTimer diag_timer_;
  sensor_msgs::JointState state_;

  ros::SteadyTime next_connect_;
  double backoff_ = 0.0;
  ros::SteadyTime next_errors_;
  std::optional<JointVector> last_q_;  // previous reported angles, for the velocity
  ros::Time last_q_stamp_;
  std::string last_error_;
  std::uint16_t board_errors_ = 0;  // OR of every Get Errors reply since start
  std::uint64_t connects_ = 0, disconnects_ = 0, io_errors_ = 0, ticks_ = 0;
};

}  // namespace asc_fish
