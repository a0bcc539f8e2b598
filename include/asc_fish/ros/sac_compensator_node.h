#pragma once
// SacCompensatorNode: the local module on the ROS graph. It only translates: the state from
// fish/odom and fish/joint_states, the goal from fish/target, and the CPG's command of this tick
// go through compensatorObservation() into a core Compensator (Sac or Ddpg), whose action is
// published on fish/compensation with the tick's stamp. Each fish/cpg_command is one control
// tick. An input missing, invalid, or stamped more than ~input_timeout away from the tick gives a
// zero compensation, never a stale one. With learning on it samples exploring actions, stores
// (s, a, r, s') with the eq. 7 reward of the next tick and makes ~updates_per_tick gradient steps.
// With ~wait_for_state (lockstep simulation) a CPG command stamped t is answered only once odometry
// and joint states stamped t (or later) are in, so the policy always sees the state of its own tick
// whatever order the three messages arrive in; a command still waiting when the next one arrives is
// answered then with what there is. The compensation copies the CPG command's frame_id, so the
// episode-start marker (episode_marker.h) reaches the mux; that marker also ends the transition chain
// and starts the observation noise that ~set_observation_noise asked for (randomised episodes).
// With ~path_dir (a path results folder, train_path) it holds one policy per segment and acts with
// the one of the waypoint in force: the segment whose waypoint is fish/target (the nearest one); a
// segment trained as the CPG alone compensates with zero. At a switch the new policy's output fades in
// from the compensation in force over 0.2 s (core switchFade), as in training.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>

#include "asc_fish/FilePath.h"
#include "asc_fish/FishEnergy.h"
#include "asc_fish/JointCommand.h"
#include "asc_fish/SetObservationNoise.h"
#include "asc_fish/core/episode/power_meter.h"
#include "asc_fish/SetupLearner.h"
#include "asc_fish/core/episode/graph_episode.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/sim/episode_world.h"
#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/util/random.h"

namespace asc_fish {

class SacCompensatorNode {
 public:
  struct Params {
    CompensatorConfig compensator;  // algorithm, k_l (action_scale), sizes, learner settings, seed
    std::string policy_file;        // loaded at start when not empty
    bool k_l_given = false;         // ~k_l set: a policy_file of another scale is refused; else the file's
    std::string path_dir;           // a path results folder: one policy per segment (not with policy_file)
    double file_wait = 0.0;         // s to wait for policy_file to appear (file_wait.h)
    double input_timeout = 0.1;     // s
    bool deterministic = true;      // with learning off: the mean action (else a sample)
    bool learning = false;          // learning at start
    bool active = true;             // compensating at start (false: zero output, no learning)
    bool wait_for_state = false;    // hold a tick until the state of its stamp has arrived
    int updates_per_tick = 1;
    double v_cap = 0.22;            // m/s, eq. 7's v_o (as config/task*.yaml)
    double reward_beta = 0.05;      // eq. 7's beta, 1/(m/s) per W
    // ~power_meter: the reward's power is the servo rail's meter (fish/power_meter), its energy
    // over the tick [previous tick, this tick] (PowerMeter) divided by the tick's length, as the
    // trainer's energy_source power scores the episode. ~power_timeout: the PowerMeter's, s.
    bool power_meter = false;
    double power_timeout = 0.1;
  };

  // Reads and validates every parameter from the private handle. Throws std::invalid_argument
  // naming the parameter and its value.
  static Params readParams(const ros::NodeHandle& pnh);

  // Reads the parameters and loads policy_file (throws on either) before it subscribes.
  SacCompensatorNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);
  void onTarget(const geometry_msgs::PointStamped::ConstPtr& msg);
  void onEnergy(const FishEnergy::ConstPtr& msg);
  void onCpgCommand(const asc_fish::JointCommand::ConstPtr& msg);  // the control tick
  void answer(const asc_fish::JointCommand::ConstPtr& msg);
  void answerPendingIfStateArrived();
  bool onSetLearning(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onSetActive(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onLoadPolicy(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res);
  // Loads a policy file, rebuilding the compensator for a file of another observation (not while
  // learning); a file that does not fit leaves the compensator as it was.
  void loadPolicyOfItsObservation(const std::string& path);
  bool onSavePolicy(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res);
  // The whole learner (networks, optimisers, replay buffer, random stream): the graph trainer's checkpoint.
  bool onLoadLearner(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res);
  bool onSaveLearner(asc_fish::FilePath::Request& req, asc_fish::FilePath::Response& res);
  // A trainer's learner and how it learns (SetupLearner.srv).
  bool onSetupLearner(asc_fish::SetupLearner::Request& req, asc_fish::SetupLearner::Response& res);
  // Loads a learner file, taking its config when not learning (adoptedLearnerConfig); a file that
  // does not fit leaves the node as it was.
  void loadLearnerOfItsConfig(const std::string& path);
  // Learning, this tick (observation obs) ends the previous tick's transition: stores it and
  // updates. Returns true when the episode is over (the trainer's task said so): nothing to act on.
  bool learnFromTick(const std_msgs::Header& header, const Eigen::VectorXd& obs);
  bool onSetObservationNoise(asc_fish::SetObservationNoise::Request& req, asc_fish::SetObservationNoise::Response& res);
  // Runs a file action for a service: success, or the reason in the reply; the node keeps running.
  bool fileService(const char* what, const std::string& path, asc_fish::FilePath::Response& res,
                   const std::function<void(const std::string&)>& action);

  void publish(const std_msgs::Header& header, const JointVector& action);
  bool fresh(const ros::Time& tick, const ros::Time& stamp) const;

  // The policy that acts now: the segment's with ~path_dir (null: the CPG alone), else compensator_.
  Compensator* acting();

  Params params_;
  std::unique_ptr<Compensator> compensator_;
  std::vector<std::unique_ptr<Compensator>> segment_policies_;  // ~path_dir: per segment, null = CPG alone
  std::vector<Eigen::Vector2d> segment_waypoints_;
  int segment_ = 0;
  // The fade of a switch of segment (switchFade): pending until the next tick, then for 0.2 s.
  bool fade_pending_ = false, fading_ = false;
  JointVector fade_offset_ = JointVector::Zero();
  JointVector last_published_ = JointVector::Zero();
  asc_fish::JointCommand last_out_;  // the last compensation, sent again for a lockstep resend
  bool have_last_out_ = false;
  ros::Time fade_start_;
  bool learning_ = false;
  bool active_ = true;

  FishState state_;
  bool have_odom_ = false, have_joints_ = false, have_target_ = false;
  ros::Time odom_stamp_, joints_stamp_;
  // fish/energy, once the simulator has published one: the tick's mean power for the reward.
  bool have_energy_ = false;
  ros::Time energy_stamp_;
  double tick_power_ = 0.0;
  // ~power_meter: the rail's samples, the stamp of the tick previous_obs_ is of.
  void onPowerMeter(const sensor_msgs::BatteryState::ConstPtr& msg);
  std::optional<PowerMeter> meter_;
  ros::Time previous_tick_;
  ros::Subscriber power_sub_;
  double tick_energy_ = 0.0;  // fish/energy's energy since the reset, at energy_stamp_
  double metered_energy_ = 0.0;  // ~power_meter with a trainer's task: the rail's since the episode's start
  asc_fish::JointCommand::ConstPtr pending_;  // a tick waiting for its state (wait_for_state)
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();

  // Noise on what the policy sees (not on its reward), as Rollout adds it: set for the next episode,
  // in force from its start marker, its stream restarted there.
  ObservationNoise next_noise_, noise_;
  std::uint64_t next_noise_seed_ = 0;
  Rng noise_rng_;

  // The previous tick's observation and action, waiting for their reward and next state.
  bool have_previous_ = false;
  Eigen::VectorXd previous_obs_, previous_action_;
  // A trainer's task (~setup_learner): each learning episode scored by it, from its start marker (or
  // the first learning tick where there is none, a real fish) to its end.
  std::optional<TaskSpec> learning_task_;
  int updates_per_tick_ = 1;
  std::unique_ptr<GraphEpisode> episode_;
  ros::Time episode_start_;
  bool seen_marker_ = false;  // a simulator's episode-start markers come: episodes start only at one
  // The observation's course filter, restarted at each episode-start marker.
  CompensatorObserver observer_;

  ros::Publisher compensation_pub_;
  ros::Subscriber odom_sub_, joints_sub_, energy_sub_, target_sub_, cpg_sub_;
  ros::ServiceServer set_learning_srv_, set_active_srv_, load_srv_, save_srv_, load_learner_srv_, save_learner_srv_,
      setup_learner_srv_, set_noise_srv_;
};

}  // namespace asc_fish
