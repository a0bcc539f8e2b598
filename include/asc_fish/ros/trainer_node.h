#pragma once
// TrainerNode: Adversarial Structured Control training on the ROS graph (docs/trainer.md).
// It only translates: the training itself is the core Trainer, over a core InprocBackend (backend
// inproc) or over this node as a SerialBackend (backend graph: every episode through the topics),
// run in a worker thread while the main thread spins ROS. The node publishes their
// progress on trainer/status, the task's current target on fish/target, and turns the live nodes'
// services into what the core needs: cpg_global/set_params, sac_compensator/load_policy,
// save_policy, set_learning, set_observation_noise, mujoco_fish_sim/reset, pause and set_world
// (randomised training: each training episode's world, as in process), and the states on fish/odom +
// fish/joint_states (+ fish/energy) into a core GraphEpisodeFeed, which pairs them into ticks of a
// GraphEpisode and keeps a real fish's operator protocol (demonstration episodes, and every graph
// episode).
// Every parameter is read and checked in readParams() before anything is advertised.
#include <geometry_msgs/PointStamped.h>
#include <asc_fish/FishEnergy.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/graph_episode_feed.h"
#include "asc_fish/core/episode/swim_back.h"
#include "asc_fish/core/episode/tank_walls.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/training/inproc_backend.h"
#include "asc_fish/core/training/trainer.h"

namespace asc_fish {

class TrainerNode : public SerialBackend {
 public:
  enum class Backend { kInproc, kGraph };
  struct Params {
    std::string task_path;          // ~task (required)
    std::string train_config_path;  // ~train_config (empty or unset: the task's, trainConfigOf)
    std::string init = "hand";      // ~init: hand | random | random:N | a CPG parameter file | a results folder
    long seed = -1;                 // ~seed: overrides the config's seeds when >= 0
    int threads = 2;                // ~threads: ES evaluation threads (inproc), [1, 64]
    std::string results_dir;        // ~results_dir (required)
    Backend backend = Backend::kInproc;
    std::string model_path;         // ~model_path (inproc; graph: the simulator's, the nominal world of ~randomisation)
    bool demo = true;               // ~demo: a demonstration episode through the graph after each phase
    bool autostart = true;
    bool shutdown_when_done = true;
    // ~real_fish: no sim reset. Before each graph episode the fish is held at the safe pose
    // (fish/estop) until the operator calls ~next_episode; ~start_tolerance and ~tracker_timeout
    // are GraphEpisodeFeed's (a start farther from the task's is not scored; a tick is a joint-state
    // message with the tracker's newest odometry, at most that old).
    bool real_fish = false;
    double start_tolerance = 0.3;   // m, (0, 100]
    // ~reset (real fish): operator (the fish is held until ~next_episode) or swim_back (the core
    // SwimBack swims it back to the start through the graph; the operator is asked only after
    // ~swim_back_failures failed attempts, [1, 100], each at most ~swim_back_timeout s, (0, 3600]).
    std::string reset = "operator";
    int swim_back_failures = 8;
    double swim_back_timeout = 150.0;
    // ~swim_back_gait: "best" (the best verified CPG so far, before it the initial gait) or a CPG
    // parameter file the return always swims with. A gait trained for a target off the start's
    // heading (task 2) swims a curve that the swim back's heading law cannot hold.
    std::string swim_back_gait_path = "best";
    std::optional<CpgParams> swim_back_gait;
    double tracker_timeout = 0.1;   // s, (0, 10]
    // ~energy_source: measured (fish/energy, the simulator's integral; default in simulation),
    // efforts (integrated from fish/joint_states at the tick rate) or power (the servo rail's
    // meter on fish/power_meter, sensor_msgs/BatteryState, integrated over each tick; default with
    // real_fish; docs/power_meter.md). ~power_timeout: s, (0, 10], the oldest a meter sample may be
    // at a tick, and the widest gap between samples.
    std::string energy_source = "measured";
    bool measured_energy = true;
    bool metered_energy = false;
    double power_timeout = 0.1;
    double episode_timeout = 300.0; // ~episode_timeout: wall s for one graph episode, (0, 86400]
    double service_wait = 30.0;     // ~service_wait: wall s a needed graph service may take to appear, (0, 3600]
    // ~tank: the tank's walls ("x_min x_max y_min y_max", m; "" = none). A graph episode whose tracked
    // nose comes within ~wall_margin (m, [0, 10], default 0.2) of a wall ends there, named, scored
    // as a miss (GraphEpisode::setWalls); a task whose start or a target is not inside with that
    // margin is refused at start.
    std::optional<TankWalls> tank;
    double wall_margin = 0.2;
    // What the files above hold, loaded and validated.
    TaskSpec task;
    TrainConfig config;
    CpgParams initial;
    FinetuneSource from;  // ~init a results folder: the fine-tune's source (training_start.h)
  };

  // Throws ParameterError naming the parameter and the bad value (or the file and what is wrong).
  static Params readParams(const ros::NodeHandle& pnh);

  TrainerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TrainerNode() override;
  // Spins until ROS shuts down (with shutdown_when_done: when training ends). Throws when training
  // failed, so the process exits non-zero.
  void run();

  // SerialBackend: one episode through the graph.
  std::string name() const override { return "graph"; }
  // Of the simulator's model file (~model_path, which train.launch gives both); none on a real fish.
  std::string modelHash() const override;
  EpisodeMetrics runEpisode(const CpgParams& params) override;
  void setLearning(bool on) override;
  void setCompensating(bool on) override;
  // mujoco_fish_sim/set_world and sac_compensator/set_observation_noise; the start offset goes
  // with the next resets.
  void applyWorld(const EpisodeWorld* world) override;
  void savePolicy(const std::string& path) override;
  void loadPolicy(const std::string& path) override;
  void saveLearner(const std::string& path) override;
  void loadLearner(const std::string& path) override;

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);
  void onEnergy(const FishEnergy::ConstPtr& msg);
  // energy_source power: the meter's samples to the feed; a refused one is named (log, /diagnostics).
  void onPowerMeter(const sensor_msgs::BatteryState::ConstPtr& msg);
  // /diagnostics "trainer: power meter": the last problem (kept 5 s), or whether samples come.
  void publishMeterDiagnostics();
  void meterProblem(const std::string& why);  // kept for /diagnostics
  // One graph episode; runEpisode runs it again when it is not scored (EpisodeNotScored).
  EpisodeMetrics runEpisodeOnce(const CpgParams& params);
  bool onStart(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onStop(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onNextEpisode(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // Real fish: fish/estop.
  void hold(bool on);
  // Real fish: holds the fish at the safe pose, asks for ~next_episode (the feed's lock is held).
  void askOperator();
  // Real fish, ~reset swim_back: drives the fish back to the task's start through the graph (the best
  // verified CPG, or the initial one, steered by core SwimBack; compensation off; the estop for the
  // glides) and starts the episode there; after ~swim_back_failures failed attempts the operator is
  // asked. Throws when stopped (the fish held, nothing scored). `candidate` is set again at the end.
  void returnToStart(const CpgParams& candidate);
  // results_dir/returns.csv (a row per return: the start the next episode had) and returns.json (totals).
  void recordReturn(double time_s, double energy_j, int attempts, const std::string& outcome, const Pose2D& start);
  // returns.json's totals, when a run into this folder made returns before (a restart, a resume).
  void loadReturnTotals();

  void startWorker();
  void work();
  void onProgress(const TrainerProgress& p);
  void onPhaseDone(const Phase& phase, const CpgParams& params, const std::string& policy_path);
  void publishStatus(const std::string& state, const std::string& message = "");
  void shutdownAfterLastLog();
  void publishTarget(const Eigen::Vector2d& target);
  // Calls a live node's service; false (with a throttled warning) when it is not there. Throws
  // when `required` and the call fails.
  template <class Srv>
  bool call(const std::string& name, Srv& srv, bool required);
  void setCpgParams(const CpgParams& params, bool required);
  // A real fish's episode starts from the CPG's reset state (cpg_global ~restart).
  void restartCpg();
  // A sac_compensator file service (waits up to 30 s for it); throws when it fails.
  void fileCall(const char* service, const std::string& path);
  void pauseSim(bool pause);

  ros::NodeHandle nh_, pnh_;
  Params params_;
  std::unique_ptr<InprocBackend> inproc_;  // backend inproc; graph: null, this node is the backend
  std::unique_ptr<Trainer> trainer_;
  std::unique_ptr<GraphEpisodeFeed> feed_;  // made before the subscriptions that fill it

  ros::Publisher status_pub_, target_pub_, estop_pub_;
  ros::Subscriber odom_sub_, joints_sub_, energy_sub_, power_sub_;
  ros::Publisher diag_pub_;
  ros::WallTimer diag_timer_;
  std::mutex meter_mutex_;  // guards the two below (callbacks and the worker)
  std::string meter_problem_;
  ros::Time meter_problem_time_, meter_newest_;
  ros::ServiceServer start_srv_, stop_srv_, next_srv_;

  std::thread worker_;
  std::atomic<bool> running_{false}, stop_{false}, failed_{false}, done_{false};
  std::mutex status_mutex_;
  TrainerProgress last_progress_;
  std::string last_phase_, last_module_;
  int last_round_ = 0;
  Pose2D start_offset_;  // of the world in force (applyWorld), added to the task's start
  std::string initial_learner_;  // graph: the learner built in the core, handed to sac_compensator
  bool learning_on_ = false;     // as last switched (setLearning)
  bool compensating_on_ = false; // as last switched (setCompensating)
  std::unique_ptr<SwimBack> swim_back_;  // made at the first return; what it learns of the fish carries on
  int returns_ = 0, return_operator_calls_ = 0;
  double return_time_s_ = 0.0, return_energy_j_ = 0.0;
};

}  // namespace asc_fish
