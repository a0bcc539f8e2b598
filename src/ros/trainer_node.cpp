#include "asc_fish/ros/trainer_node.h"

#include <asc_fish/FilePath.h>
#include <asc_fish/FishEnergy.h>
#include <asc_fish/ResetSim.h>
#include <asc_fish/SetCpgParams.h>
#include <asc_fish/SetWorld.h>
#include <asc_fish/SetupLearner.h>
#include <asc_fish/TrainerStatus.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_srvs/SetBool.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "asc_fish/core/learning/learner_config.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/training/training_start.h"
#include "asc_fish/core/training/checkpoint.h"
#include "asc_fish/core/training/train_tool.h"
#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/format.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/observation_noise_msg.h"
#include "asc_fish/ros/param_reader.h"
#include "asc_fish/core/util/stopped.h"

namespace asc_fish {
namespace {

const std::string kSource = ASC_FISH_SOURCE_DIR;
const char* kSimReset = "mujoco_fish_sim/reset";
const char* kSimPause = "mujoco_fish_sim/pause";
const char* kSimSetWorld = "mujoco_fish_sim/set_world";
const char* kSetNoise = "sac_compensator/set_observation_noise";
const char* kCpgSet = "cpg_global/set_params";
const char* kCpgRestart = "cpg_global/restart";
const char* kLoadPolicy = "sac_compensator/load_policy";
const char* kSavePolicy = "sac_compensator/save_policy";
const char* kSetLearning = "sac_compensator/set_learning";
const char* kSetActive = "sac_compensator/set_active";
const char* kSaveLearner = "sac_compensator/save_learner";
const char* kSetupLearner = "sac_compensator/setup_learner";
constexpr int kServiceAttempts = 3;
constexpr double kServiceRetryWait = 0.5;  // s of wall time

}  // namespace

TrainerNode::Params TrainerNode::readParams(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  Params p;
  p.task_path = r.required<std::string>("task");
  // Empty or unset: the task's train_config (trainConfigOf), read once the task is loaded below.
  p.train_config_path = r.get<std::string>("train_config", "");
  p.init = r.get<std::string>("init", "hand");
  p.seed = r.intInRange("seed", -1, -1, 2000000000);
  p.threads = r.intInRange("threads", 2, 1, 64);
  p.results_dir = r.required<std::string>("results_dir");
  if (p.results_dir.empty()) r.reject("results_dir", "is empty: give a folder for the results");
  const std::string backend = r.get<std::string>("backend", "inproc");
  if (backend == "inproc") p.backend = Backend::kInproc;
  else if (backend == "graph") p.backend = Backend::kGraph;
  else r.reject("backend", "= '" + backend + "' must be 'inproc' or 'graph'");
  p.model_path = r.get<std::string>("model_path", defaultModelPath());
  const std::string randomisation = r.get<std::string>("randomisation", "");
  p.demo = r.get<bool>("demo", true);
  p.autostart = r.get<bool>("autostart", true);
  p.shutdown_when_done = r.get<bool>("shutdown_when_done", true);
  p.real_fish = r.get<bool>("real_fish", false);
  // A real fish's driver (the Maestro) reports no efforts: its energy comes from a meter.
  p.energy_source = r.get<std::string>("energy_source", p.real_fish ? "power" : "measured");
  p.measured_energy = p.energy_source == "measured";
  p.metered_energy = p.energy_source == "power";
  if (p.energy_source != "measured" && p.energy_source != "efforts" && p.energy_source != "power") {
    r.reject("energy_source", "= '" + p.energy_source + "' must be 'measured' (fish/energy), 'efforts' (from " +
                                  "fish/joint_states) or 'power' (a meter on fish/power_meter)");
  }
  p.power_timeout = r.inRange("power_timeout", p.power_timeout, 1e-3, 10.0);
  p.episode_timeout = r.inRange("episode_timeout", 300.0, 1e-3, 86400.0);
  p.service_wait = r.inRange("service_wait", p.service_wait, 1e-3, 3600.0);
  p.start_tolerance = r.inRange("start_tolerance", p.start_tolerance, 1e-6, 100.0);
  p.tracker_timeout = r.inRange("tracker_timeout", p.tracker_timeout, 1e-6, 10.0);
  p.reset = r.get<std::string>("reset", p.reset);
  if (p.reset != "operator" && p.reset != "swim_back") {
    r.reject("reset", "= '" + p.reset + "' must be 'swim_back' (the fish swims back to the start) or 'operator'");
  } else if (p.reset == "swim_back" && !p.real_fish) {
    r.reject("reset", "= 'swim_back' needs ~real_fish (in simulation the simulator resets the fish)");
  }
  p.swim_back_failures = r.intInRange("swim_back_failures", p.swim_back_failures, 1, 100);
  p.swim_back_timeout = r.inRange("swim_back_timeout", p.swim_back_timeout, 1.0, 3600.0);
  p.swim_back_gait_path = r.get<std::string>("swim_back_gait", p.swim_back_gait_path);
  if (p.swim_back_gait_path != "best") {
    try {
      p.swim_back_gait = loadCpgParams(p.swim_back_gait_path);
    } catch (const std::exception& e) {
      r.reject("swim_back_gait", "= '" + p.swim_back_gait_path + "' (\"best\" or a CPG parameter file): " + e.what());
    }
  }
  if (p.real_fish && p.backend != Backend::kGraph) r.reject("real_fish", "= true needs ~backend graph");

  // The files: a missing or malformed one stops the node, naming the parameter and the file.
  try {
    p.task = loadTaskSpec(p.task_path);
  } catch (const std::exception& e) {
    r.reject("task", "= '" + p.task_path + "': " + e.what());
  }
  // The tank (graph episodes): its walls, and the task must fit in them.
  const std::string tank = r.get<std::string>("tank", "");
  p.wall_margin = r.inRange("wall_margin", p.wall_margin, 0.0, 10.0);
  if (!tank.empty()) {
    try {
      p.tank = parseTankWalls(tank, "tank");
      const std::string why = p.tank->whyTaskDoesNotFit(p.task, p.wall_margin);
      if (!why.empty()) r.reject("tank", "= '" + tank + "' does not hold ~task '" + p.task_path + "': " + why);
    } catch (const std::invalid_argument& e) {
      r.reject("tank", std::string("= '") + tank + "': " + e.what());
    }
    if (p.backend != Backend::kGraph) r.reject("tank", "= '" + tank + "' needs ~backend graph (in process there is no tank)");
  }
  if (p.train_config_path.empty()) p.train_config_path = trainConfigOf(p.task);
  try {
    p.config = loadTrainConfig(p.train_config_path);
    if (p.seed >= 0) p.config.setSeed(static_cast<std::uint64_t>(p.seed));
    p.config.setThreads(p.threads);
    if (!randomisation.empty()) p.config.randomisation = randomisation;
    if (p.real_fish && randomisation.empty() && !p.config.randomisation.empty()) {
      // A real fish swims in the one world there is: the train config's randomised worlds (the
      // shipped task configs have them) become that world, and each phase is verified in it alone.
      ROS_WARN("trainer: a real fish swims in its one world: train_config '%s' randomises (%s, verify_worlds %d), "
               "trained and verified in the fish's own world instead",
               p.train_config_path.c_str(), p.config.randomisation.c_str(), p.config.verify_worlds);
      p.config.randomisation.clear();
      p.config.verify_worlds = 0;
    }
    p.config.validate();
  } catch (const std::exception& e) {
    r.reject("train_config", "= '" + p.train_config_path + "': " + e.what());
  }
  try {
    const TrainingStart start = trainingStart(p.init, p.config.seed);
    p.initial = start.cpg;
    p.from = start.from;
  } catch (const std::exception& e) {
    r.reject("init", "= '" + p.init + "' (hand, random, random:N, a CPG parameter file or a results folder): " + e.what());
  }
  if (!p.config.randomisation.empty()) {
    // A real fish swims in the one world there is: only the simulator's can be changed.
    if (p.real_fish) r.reject("randomisation", "= '" + p.config.randomisation + "': a real fish's world cannot be randomised");
    try {
      loadRandomisationConfig(p.config.randomisation);
    } catch (const std::exception& e) {
      r.reject("randomisation", "= '" + p.config.randomisation + "': " + e.what());
    }
  }
  // Through the graph the servo_mux clamps the compensation at its own limit: a K_l beyond it would
  // train another controller than in process (where the clamp is widened to K_l).
  double mux_limit = 0.0;
  if (p.backend == Backend::kGraph && ros::NodeHandle().getParam("servo_mux/compensation_limit", mux_limit) &&
      mux_limit < p.config.compensator.action_scale) {
    r.reject("train_config", "= '" + p.train_config_path + "': compensator.k_l " + toText(p.config.compensator.action_scale) +
                               " is beyond servo_mux's compensation_limit " + toText(mux_limit) +
                               " (config/servo_mux.yaml): raise it to train this config through the graph");
  }
  // Randomised through the graph, the model gives the nominal world the randomisation scales.
  if ((p.backend == Backend::kInproc || !p.config.randomisation.empty()) && !std::filesystem::exists(p.model_path)) {
    r.reject("model_path", "= '" + p.model_path + "': no such file");
  }
  r.refuseIfAny();
  return p;
}

TrainerNode::TrainerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), params_(readParams(pnh)) {
  // The trainer is built (and a checkpoint of another run refused) before anything is advertised.
  try {
    EpisodeBackend* backend = this;
    if (params_.backend == Backend::kInproc) {
      inproc_ = std::make_unique<InprocBackend>(FishSim(params_.model_path), params_.task, params_.config);
      backend = inproc_.get();
    } else if (!params_.config.randomisation.empty()) {
      setTrainingWorlds(TrainingWorlds(params_.config.randomisation, params_.config.seed,
                                       worldParamsOf(*FishSim(params_.model_path).model())));
    }
    if (params_.backend == Backend::kGraph) {
      // The learner is built here as InprocBackend builds it (learnerConfig, the same seed) and
      // handed to sac_compensator (~setup_learner), which learns with its config, not its own.
      std::filesystem::create_directories(std::filesystem::path(params_.results_dir) / "checkpoint");
      initial_learner_ = (std::filesystem::path(params_.results_dir) / "checkpoint" / "graph_initial_learner.bin").string();
      makeCompensator(learnerConfig(params_.config))->saveLearner(initial_learner_);
    }
    trainer_ = std::make_unique<Trainer>(*backend, params_.task, params_.config, params_.initial, params_.results_dir,
                                         params_.from);
  } catch (const std::exception& e) {
    throw ParameterError("parameter " + pnh_.resolveName("results_dir") + " = '" + params_.results_dir + "': " + e.what());
  }
  GraphEpisodeFeed::Config feed;
  feed.real_fish = params_.real_fish;
  feed.measured_energy = params_.measured_energy;
  feed.start_tolerance = params_.start_tolerance;
  feed.tracker_timeout = params_.tracker_timeout;
  feed.metered = params_.metered_energy;
  feed.power_timeout = params_.power_timeout;
  GraphEpisodeFeed::Hooks hooks;
  hooks.skipped = [](const std::string& why) { ROS_WARN_THROTTLE(5.0, "trainer: %s", why.c_str()); };
  hooks.refused = [](const std::string& why) { ROS_WARN("trainer: %s", why.c_str()); };
  hooks.askOperator = [this] { askOperator(); };
  // The fish is released only once the CPG has restarted (runEpisodeOnce): released before, the mux
  // stepped a tick towards the old oscillator state's command, mid-stroke, and back.
  hooks.operatorCame = [this] { publishStatus("running"); };
  hooks.newTarget = [this](const Eigen::Vector2d& target) { publishTarget(target); };
  hooks.ok = [] { return ros::ok(); };
  feed_ = std::make_unique<GraphEpisodeFeed>(feed, hooks, stop_);
  status_pub_ = nh_.advertise<TrainerStatus>("trainer/status", 100, true);
  target_pub_ = nh_.advertise<geometry_msgs::PointStamped>("fish/target", 1, true);
  odom_sub_ = nh_.subscribe("fish/odom", 1000, &TrainerNode::onOdom, this, ros::TransportHints().tcpNoDelay());
  joints_sub_ = nh_.subscribe("fish/joint_states", 1000, &TrainerNode::onJointStates, this, ros::TransportHints().tcpNoDelay());
  if (params_.measured_energy) {
    energy_sub_ = nh_.subscribe("fish/energy", 1000, &TrainerNode::onEnergy, this, ros::TransportHints().tcpNoDelay());
  }
  if (params_.metered_energy) {
    diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    power_sub_ = nh_.subscribe("fish/power_meter", 1000, &TrainerNode::onPowerMeter, this, ros::TransportHints().tcpNoDelay());
    // Wall time: the simulation may be paused, and the meter still be named.
    diag_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishMeterDiagnostics(); });
  }
  start_srv_ = pnh_.advertiseService("start", &TrainerNode::onStart, this);
  stop_srv_ = pnh_.advertiseService("stop", &TrainerNode::onStop, this);
  if (params_.real_fish) {
    next_srv_ = pnh_.advertiseService("next_episode", &TrainerNode::onNextEpisode, this);
    estop_pub_ = nh_.advertise<std_msgs::Bool>("fish/estop", 1, true);
    hold(true);  // a fish in the water is held until the training drives it
  }
  publishTarget(params_.task.targets.front());

  const auto& phases = trainer_->phases();
  ROS_INFO("trainer: backend %s, task %s, %zu phases, %ld training episodes planned, %d threads, seed %lu -> %s",
           params_.backend == Backend::kInproc ? "inproc" : "graph", params_.task.name.c_str(), phases.size(),
           plannedEpisodes(phases), params_.config.threads, static_cast<unsigned long>(params_.config.seed),
           params_.results_dir.c_str());
  if (trainer_->resumed()) {
    ROS_INFO("trainer: resuming after phase %d of %zu (%ld episodes done)", trainer_->completedPhases(), phases.size(),
             trainer_->episodes());
  }
  if (params_.real_fish) loadReturnTotals();
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_progress_.episode = trainer_->episodes();
    last_progress_.total_episodes = plannedEpisodes(phases);
  }
  publishStatus("stopped");
}

TrainerNode::~TrainerNode() {
  stop_ = true;
  feed_->wake();
  if (worker_.joinable()) worker_.join();
}

void TrainerNode::run() {
  if (params_.autostart) startWorker();
  else ROS_INFO("trainer: waiting for ~start");
  ros::spin();
  stop_ = true;
  feed_->wake();
  if (worker_.joinable()) worker_.join();
  if (failed_) throw std::runtime_error("training failed (see the error above)");
}

void TrainerNode::startWorker() {
  if (worker_.joinable()) worker_.join();
  stop_ = false;
  running_ = true;
  worker_ = std::thread(&TrainerNode::work, this);
}

void TrainerNode::work() {
  try {
    // The graph runs only during demonstration (or graph) episodes: paused, it does not take CPU
    // from the in-process rollouts.
    pauseSim(true);
    // The sac_compensator node may have restarted since the last run: switch everything again.
    forgetSwitches();
    // Before any compensator phase has finished, the learner is the initial one (a phase that
    // starts loads its own start, the checkpoint's after one has finished).
    if (params_.backend == Backend::kGraph && !trainer_->compensatorActive()) loadLearner(initial_learner_);
    const bool done = trainer_->run([this](const TrainerProgress& p) { onProgress(p); }, &stop_, -1,
                                    [this](const Phase& ph, const CpgParams& c, const std::string& pol) {
                                      onPhaseDone(ph, c, pol);
                                    });
    if (done) {
      done_ = true;
      publishStatus("done");
      ROS_INFO("trainer: done: %ld episodes; results in %s (summary.json, episodes.csv, cpg_params.yaml)",
               trainer_->episodes(), params_.results_dir.c_str());
    } else {
      publishStatus("stopped");
      ROS_INFO("trainer: stopped after phase %d; call ~start (or start the node again) to resume",
               trainer_->completedPhases());
    }
    running_ = false;
    if (done && params_.shutdown_when_done) shutdownAfterLastLog();
  } catch (const std::exception& e) {
    ROS_FATAL("trainer: training failed: %s", e.what());
    failed_ = true;
    running_ = false;
    publishStatus("error", std::string("training failed: ") + e.what());
    shutdownAfterLastLog();
  }
}

void TrainerNode::shutdownAfterLastLog() {
  // roscpp hands /rosout lines to a publisher thread and ros::shutdown() drops what it has not sent:
  // the line saying why the training ended would be lost to rqt_console and the bag.
  ros::WallDuration(0.5).sleep();
  ros::shutdown();
}

std::string TrainerNode::modelHash() const {
  if (params_.real_fish || !std::filesystem::exists(params_.model_path)) return "";
  return fileHash(params_.model_path);
}

void TrainerNode::onProgress(const TrainerProgress& p) {
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_progress_ = p;
    last_phase_ = p.phase->name;
    last_module_ = toString(p.phase->module);
    last_round_ = p.phase->round;
  }
  publishStatus("running");
  ROS_INFO("trainer: %s", progressLine(p).c_str());
}

void TrainerNode::onPhaseDone(const Phase& phase, const CpgParams& params, const std::string& policy_path) {
  ROS_INFO("trainer: phase %s done; checkpoint written", phase.name.c_str());
  if (params_.backend != Backend::kInproc) return;  // the graph nodes already run the controller
  // Push the new controller to the live nodes; without them (no graph running) only warn.
  setCpgParams(params, false);
  // Before the first compensator phase the demonstration runs open loop, as the phase did.
  setCompensating(!policy_path.empty());
  if (!policy_path.empty()) {
    FilePath srv;
    srv.request.path = policy_path;
    if (call(kLoadPolicy, srv, false) && !srv.response.success) {
      ROS_WARN("trainer: %s refused %s: %s", kLoadPolicy, policy_path.c_str(), srv.response.message.c_str());
    }
  }
  if (!params_.demo) return;
  if (!ros::service::exists(kSimReset, false)) {
    ROS_WARN_THROTTLE(60.0, "trainer: no %s: demonstration episode skipped", kSimReset);
    return;
  }
  try {
    const EpisodeMetrics m = runEpisode(params);
    ROS_INFO("trainer: demonstration after %s: %s", phase.name.c_str(), m.summary().c_str());
  } catch (const std::exception& e) {
    ROS_WARN("trainer: demonstration after %s failed: %s", phase.name.c_str(), e.what());
  }
}

void TrainerNode::publishStatus(const std::string& state, const std::string& message) {
  TrainerStatus s;
  s.header.stamp = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    s.phase = last_phase_;
    s.module = last_module_;
    s.round = last_round_;
    s.episode = last_progress_.episode;
    s.episodes_total = last_progress_.total_episodes;
    s.score = last_progress_.score;
    s.speed_mps = last_progress_.speed_mps;
    s.energy_j = last_progress_.energy_j;
    s.elapsed_s = last_progress_.elapsed_s;
    s.eta_s = last_progress_.eta_s;
  }
  s.backend = params_.backend == Backend::kInproc ? "inproc" : "graph";
  s.state = state;
  s.message = message;
  status_pub_.publish(s);
}

void TrainerNode::publishTarget(const Eigen::Vector2d& target) {
  geometry_msgs::PointStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = "world";
  t.point.x = target.x();
  t.point.y = target.y();
  target_pub_.publish(t);
}

template <class Srv>
bool TrainerNode::call(const std::string& name, Srv& srv, bool required) {
  if (!ros::service::exists(name, false)) {
    if (!required) {
      ROS_WARN_THROTTLE(60.0, "trainer: no %s (is the graph running?): skipped", name.c_str());
      return false;
    }
    // roslaunch starts the nodes in no defined order, and a respawned node takes a moment to come back.
    ROS_WARN("trainer: waiting up to %.0f s (~service_wait) for %s", params_.service_wait, name.c_str());
    if (!ros::service::waitForService(name, ros::Duration(params_.service_wait))) {
      throw std::runtime_error("service " + name + " is not available after " + std::to_string(params_.service_wait) +
                               " s (~service_wait): is the graph running?");
    }
  }
  // A call whose connection fails under load (the node is up: its handlers always answer) is tried
  // again: every service the trainer calls leaves the same state when it is served twice.
  for (int attempt = 1; attempt <= kServiceAttempts; ++attempt) {
    if (ros::service::call(name, srv)) return true;
    if (attempt == kServiceAttempts || !ros::ok()) break;
    ROS_WARN("trainer: call to %s failed (attempt %d of %d): trying again in %.1f s", name.c_str(), attempt,
             kServiceAttempts, kServiceRetryWait);
    ros::WallDuration(kServiceRetryWait).sleep();
  }
  const std::string why = "call to " + name + " failed (" + std::to_string(kServiceAttempts) + " attempts)";
  if (required) throw std::runtime_error(why);
  ROS_WARN_THROTTLE(60.0, "trainer: %s", why.c_str());
  return false;
}

void TrainerNode::setCpgParams(const CpgParams& params, bool required) {
  SetCpgParams srv;
  const CpgVector v = params.toVector();
  for (int i = 0; i < kNumCpgParams; ++i) srv.request.params[i] = v(i);
  if (call(kCpgSet, srv, required) && !srv.response.success) {
    const std::string why = std::string(kCpgSet) + " refused the parameters: " + srv.response.message;
    if (required) throw std::runtime_error(why);
    ROS_WARN("trainer: %s", why.c_str());
  }
}

void TrainerNode::restartCpg() {
  std_srvs::Trigger srv;
  call(kCpgRestart, srv, true);
}

void TrainerNode::pauseSim(bool pause) {
  if (params_.real_fish || !ros::service::exists(kSimPause, false)) return;
  std_srvs::SetBool srv;
  srv.request.data = pause;
  ros::service::call(kSimPause, srv);
}

EpisodeMetrics TrainerNode::runEpisode(const CpgParams& params) {
  // An episode the meter cannot score runs again; a meter that fails this often is not coming back.
  constexpr int kMaxUnscored = 3;
  for (int attempt = 1;; ++attempt) {
    try {
      return runEpisodeOnce(params);
    } catch (const EpisodeNotScored& e) {
      ROS_ERROR("trainer: %s", e.what());
      meterProblem(e.what());
      publishMeterDiagnostics();
      if (attempt >= kMaxUnscored) {
        throw std::runtime_error(std::string(e.what()) + "; " + std::to_string(kMaxUnscored) +
                                 " episodes in a row: is the servo rail's meter publishing fish/power_meter "
                                 "(energy_source power, ~power_timeout " + std::to_string(params_.power_timeout) + " s)?");
      }
      ROS_WARN("trainer: the episode runs again (%d of %d)", attempt + 1, kMaxUnscored);
    }
  }
}

EpisodeMetrics TrainerNode::runEpisodeOnce(const CpgParams& params) {
  setCpgParams(params, params_.backend == Backend::kGraph);
  // Metered, the feed gives each state the rail's energy since the episode's first tick.
  GraphEpisode episode(params_.task, params_.measured_energy || params_.metered_energy
                                         ? GraphEpisode::Energy::kMeasured
                                         : GraphEpisode::Energy::kFromEfforts);
  if (params_.tank) episode.setWalls(*params_.tank, params_.wall_margin);
  publishTarget(episode.currentTarget());
  // A subscription that is still connecting (the simulator just started or respawned) loses the
  // reset's first state: the episode is started again rather than scored from a later tick.
  constexpr int kStartAttempts = 5;
  for (int attempt = 1;; ++attempt) {
    feed_->begin();
    try {
      std::int64_t start = 0;
      if (params_.real_fish) {
        // Nothing is learnt while the fish is held and placed or swims back; the learner's episode
        // starts at the restarted CPG's marked command.
        const bool learning = learning_on_;
        if (learning) setLearning(false);
        if (params_.reset == "swim_back") {
          returnToStart(params);
        } else {
          feed_->waitForOperator();
        }
        if (learning) setLearning(true);
        // From the CPG's reset state, as in process and in lockstep (the simulator's reset marks
        // it there), not from where the last episode or the swim back left the oscillators: ES
        // compares its candidates from the same start.
        restartCpg();
        hold(false);
        feed_->dropTicksSoFar();
      } else {
        ResetSim srv;
        srv.request.x = params_.task.start.x + start_offset_.x;
        srv.request.y = params_.task.start.y + start_offset_.y;
        srv.request.yaw = params_.task.start.yaw + start_offset_.yaw;
        call(kSimReset, srv, true);
        if (!srv.response.success) throw std::runtime_error(std::string(kSimReset) + " failed: " + srv.response.message);
        start = static_cast<std::int64_t>(srv.response.stamp.toNSec());
        pauseSim(false);
      }
      feed_->run(&episode, params_.task, start, params_.episode_timeout);
      break;
    } catch (const StartRefused&) {
      --attempt;  // not a lost start: the fish is brought back and the episode starts over, as often as it takes
    } catch (const MissedEpisodeStart& e) {
      pauseSim(true);
      if (attempt == kStartAttempts) throw;
      ROS_WARN("trainer: %s: the episode starts again (attempt %d of %d)", e.what(), attempt + 1, kStartAttempts);
    } catch (...) {
      pauseSim(true);
      throw;
    }
  }
  pauseSim(true);
  if (params_.real_fish) hold(true);  // while the trainer thinks and the operator resets the fish
  if (!episode.done()) throw std::runtime_error("shut down during an episode");
  if (episode.metrics().reason == DoneReason::kLeftTank) {
    ROS_WARN("trainer: episode ended at %s: scored as a miss", episode.wallReason().c_str());
  }
  if (feed_->skippedTicks() > 0) {
    ROS_WARN("trainer: %ld ticks of this episode were skipped (incomplete): its score is over %d ticks",
             feed_->skippedTicks(), episode.ticks());
  }
  const EpisodeMetrics m = episode.metrics();
  // Refused at the first such episode: the training would learn speed alone.
  const std::string zero = zeroEnergyProblem(m.energy_j, episode.ticks(), params_.energy_source);
  if (!zero.empty()) throw std::runtime_error(zero);
  return m;
}

void TrainerNode::hold(bool on) {
  std_msgs::Bool msg;
  msg.data = on;
  estop_pub_.publish(msg);
}

void TrainerNode::askOperator() {
  hold(true);
  ROS_WARN("trainer: the fish is held at the safe pose. Place it at the start (%.2f, %.2f, heading %.2f rad) "
           "and call %s for the next episode", params_.task.start.x, params_.task.start.y, params_.task.start.yaw,
           pnh_.resolveName("next_episode").c_str());
  std::printf("\n>>> place the fish at the start (%.2f, %.2f), then: rosservice call %s\n", params_.task.start.x,
              params_.task.start.y, pnh_.resolveName("next_episode").c_str());
  std::fflush(stdout);
  char where[160];
  std::snprintf(where, sizeof where, "place the fish at the start (%.2f, %.2f, heading %.2f rad), then call %s",
                params_.task.start.x, params_.task.start.y, params_.task.start.yaw,
                pnh_.resolveName("next_episode").c_str());
  publishStatus("waiting_for_operator", where);
}

void TrainerNode::returnToStart(const CpgParams& candidate) {
  // The controller the training trusts most so far: the best verified one, before any the initial
  // gait; or the one ~swim_back_gait names.
  CpgParams gait = params_.initial;
  std::string with = "the initial gait";
  if (params_.swim_back_gait) {
    gait = *params_.swim_back_gait;
    with = params_.swim_back_gait_path;
  } else if (!trainer_->bestPhase().empty()) {
    gait = trainer_->bestParams();
    with = "phase " + trainer_->bestPhase() + "'s gait";
  }
  if (!swim_back_) {
    SwimBackConfig c = SwimBackConfig::forStartTolerance(params_.start_tolerance);
    c.max_failures = params_.swim_back_failures;
    c.attempt_timeout = params_.swim_back_timeout;
    if (params_.tank) c.wall_margin = std::max(c.wall_margin, params_.wall_margin);
    swim_back_ = std::make_unique<SwimBack>(c, gait, params_.task.start, params_.tank);
  } else {
    swim_back_->setGait(gait);
  }
  const bool compensating = compensating_on_;
  setCompensating(false);  // the swim back steers with the CPG's offsets alone
  feed_->meterLeg(true);
  publishStatus("returning");
  const int leg = returns_ + 1;
  ROS_INFO("trainer: return %d: swimming the fish back to the start (%.2f, %.2f, heading %.2f rad) with %s", leg,
           params_.task.start.x, params_.task.start.y, params_.task.start.yaw, with.c_str());
  swim_back_->begin(0.0);  // its clock: seconds from the leg's first tracked pose
  std::int64_t origin = -1, last = 0;
  bool lost = false, operator_came = false;
  SwimBackCommand c;
  FishState s;
  // However the leg ends, what was swum was spent: a leg with a tracked pose is recorded, so its time
  // and energy stay in the totals a resumed run goes on from.
  const auto endLeg = [&](const std::string& outcome) {
    const double energy = feed_->legEnergy();
    feed_->meterLeg(false);
    if (origin >= 0) recordReturn(s.time, energy, swim_back_->attempts(), outcome, s.pose);
  };
  ros::Rate rate(50.0);
  for (;;) {
    if (stop_ || !ros::ok()) {
      hold(true);
      endLeg("stopped");
      const std::string why = "stopped during return " + std::to_string(leg) +
                              ": the fish is held at the safe pose; nothing was scored";
      ROS_INFO("trainer: %s", why.c_str());
      throw Stopped(why);
    }
    const auto tracked = feed_->newestTracked();
    // A tracker that lost the fish: hold it where it is until the tracker has it again.
    const bool fresh = tracked && (ros::Time::now() - ros::Time().fromNSec(static_cast<std::uint64_t>(tracked->first))).toSec() <=
                                      params_.tracker_timeout + 0.5;
    if (!fresh) {
      if (!lost) ROS_WARN("trainer: return %d: the tracker has lost the fish: it is held at the safe pose until it is seen again", leg);
      lost = true;
      hold(true);
      rate.sleep();
      continue;
    }
    if (tracked->first == last) {
      rate.sleep();
      continue;
    }
    last = tracked->first;
    if (origin < 0) origin = last;
    s = tracked->second;
    s.time = secondsBetween(last, origin);
    try {
      c = swim_back_->update(s);
    } catch (const std::invalid_argument& e) {
      ROS_WARN_THROTTLE(5.0, "trainer: return %d: %s: the fish is held", leg, e.what());
      hold(true);
      lost = true;
      continue;
    }
    if (!c.note.empty()) ROS_INFO("trainer: return %d: %s", leg, c.note.c_str());
    if (c.changed || lost) {
      if (c.mode == SwimBackMode::kSwim) {
        setCpgParams(c.params, true);
        publishTarget(c.target);
        hold(false);
      } else if (c.mode == SwimBackMode::kGlide) {
        hold(true);
        setCpgParams(c.params, true);
      }
      lost = false;
    }
    if (c.mode == SwimBackMode::kReady) break;
    if (c.mode == SwimBackMode::kOperator) {
      ++return_operator_calls_;
      hold(true);
      ROS_ERROR("trainer: return %d: the fish did not reach the start in %d attempts (~swim_back_failures): the "
                "operator is needed (%s)", leg, swim_back_->failures(), c.note.c_str());
      publishTarget(params_.task.targets.front());
      try {
        feed_->waitForOperator();  // throws when stopped; the episode starts when the operator is ready
      } catch (...) {
        endLeg("stopped");
        throw;
      }
      operator_came = true;
      break;
    }
    rate.sleep();
  }
  endLeg(operator_came ? "operator" : "swim_back");
  setCompensating(compensating);
  setCpgParams(candidate, true);
  publishTarget(params_.task.targets.front());
  if (!operator_came) feed_->startNow();  // the episode starts (the fish is released once the CPG has restarted)
}

void TrainerNode::loadReturnTotals() {
  // The returns a fish made for this folder before a restart were swum and spent: returns.csv keeps
  // their rows, and the totals go on from them.
  const std::filesystem::path json = std::filesystem::path(params_.results_dir) / "returns.json";
  if (!std::filesystem::exists(json)) return;
  try {
    const YAML::Node n = YAML::LoadFile(json.string());
    returns_ = n["returns"].as<int>();
    return_time_s_ = n["time_s"].as<double>();
    return_energy_j_ = n["energy_j"].as<double>();
    return_operator_calls_ = n["operator_calls"].as<int>();
    ROS_INFO("trainer: %d returns so far in %s (%.1f s, %.1f J)", returns_, json.c_str(), return_time_s_, return_energy_j_);
  } catch (const std::exception& e) {
    ROS_WARN("trainer: %s unreadable (%s): the return totals start again at 0", json.c_str(), e.what());
    returns_ = return_operator_calls_ = 0;
    return_time_s_ = return_energy_j_ = 0.0;
  }
}

void TrainerNode::recordReturn(double time_s, double energy_j, int attempts, const std::string& outcome,
                               const Pose2D& start) {
  ++returns_;
  return_time_s_ += time_s;
  return_energy_j_ += energy_j;
  ROS_INFO("trainer: return %d: %.1f s, %.1f J, %d attempt(s), %s; %s (%.3f, %.3f, heading %.3f rad)", returns_, time_s,
           energy_j, attempts, outcome.c_str(), outcome == "stopped" ? "the fish is held at" : "the episode starts at",
           start.x, start.y, std::remainder(start.yaw, 2 * M_PI));
  const std::filesystem::path dir(params_.results_dir);
  const std::filesystem::path csv = dir / "returns.csv";
  const bool header = !std::filesystem::exists(csv);
  std::FILE* f = std::fopen(csv.c_str(), "a");
  if (f) {
    if (header) std::fprintf(f, "return,episodes_done,time_s,energy_j,attempts,outcome,start_x,start_y,start_yaw\n");
    std::fprintf(f, "%d,%ld,%.3f,%.4f,%d,%s,%.4f,%.4f,%.4f\n", returns_, trainer_->episodes(), time_s, energy_j, attempts,
                 outcome.c_str(), start.x, start.y, std::remainder(start.yaw, 2 * M_PI));
    std::fclose(f);
  } else {
    ROS_WARN("trainer: cannot append to %s", csv.c_str());
  }
  writeFileAtomically((dir / "returns.json").string(),
                      format("{\"returns\": %d, \"time_s\": %.3f, \"energy_j\": %.4f, \"operator_calls\": %d}\n",
                             returns_, return_time_s_, return_energy_j_, return_operator_calls_));
}

bool TrainerNode::onNextEpisode(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  res.success = feed_->operatorReady();
  res.message = res.success ? "operator ready: the episode starts" : "no episode is waiting for the operator";
  return true;
}

void TrainerNode::setLearning(bool on) {
  learning_on_ = on;
  std_srvs::SetBool srv;
  srv.request.data = on;
  call(kSetLearning, srv, true);
  if (!srv.response.success) throw std::runtime_error(std::string(kSetLearning) + " refused: " + srv.response.message);
}

void TrainerNode::setCompensating(bool on) {
  compensating_on_ = on;
  std_srvs::SetBool srv;
  srv.request.data = on;
  call(kSetActive, srv, params_.backend == Backend::kGraph);
}

void TrainerNode::applyWorld(const EpisodeWorld* world) {
  // An empty request restores the model's own world; zero noise is none.
  SetWorld w;
  SetObservationNoise n;
  if (world) {
    for (const std::string& key : worldParamKeys()) {
      w.request.keys.push_back(key);
      w.request.values.push_back(worldParam(world->params, key));
    }
    w.request.command_delay_ticks = world->params.command_delay_ticks;
    toRequest(world->noise, world->noise_seed, &n.request);
  }
  call(kSimSetWorld, w, true);
  if (!w.response.success) throw std::runtime_error(std::string(kSimSetWorld) + " refused the world: " + w.response.message);
  call(kSetNoise, n, true);
  if (!n.response.success) throw std::runtime_error(std::string(kSetNoise) + " refused: " + n.response.message);
  start_offset_ = world ? world->start_offset : Pose2D{};
  ROS_DEBUG("trainer: world %s", world ? describe(*world).c_str() : "nominal");
}

void TrainerNode::fileCall(const char* service, const std::string& path) {
  FilePath srv;
  srv.request.path = path;
  // On resume the node may be starting together with sac_compensator: call() waits ~service_wait for it.
  call(service, srv, true);
  if (!srv.response.success) throw std::runtime_error(std::string(service) + " failed: " + srv.response.message);
}

void TrainerNode::savePolicy(const std::string& path) { fileCall(kSavePolicy, path); }
void TrainerNode::loadPolicy(const std::string& path) { fileCall(kLoadPolicy, path); }
void TrainerNode::saveLearner(const std::string& path) { fileCall(kSaveLearner, path); }
void TrainerNode::loadLearner(const std::string& path) {
  // Learning off first: the node takes the file's config only then (a node still learning for an
  // earlier trainer would refuse another config), and switches are sent again after.
  setLearning(false);
  forgetSwitches();
  SetupLearner srv;
  // As in process, the learner learns with this training's config whatever the file's (a fine-tune's
  // start was trained with another schedule): the node adopts the file's, so it gets a copy in it.
  srv.request.path = learnerFileInConfig(
      path, learnerConfig(params_.config),
      (std::filesystem::path(params_.results_dir) / "checkpoint" / "graph_loaded_learner.bin").string());
  if (srv.request.path != path) {
    ROS_INFO("trainer: the learner of %s, made with another config, goes to sac_compensator as %s in this "
             "training's (%s)", path.c_str(), srv.request.path.c_str(),
             describeCompensatorConfig(learnerConfig(params_.config)).c_str());
  }
  srv.request.task = taskSpecToYaml(params_.task);
  srv.request.updates_per_tick = params_.config.updates_per_tick;
  call(kSetupLearner, srv, true);
  if (!srv.response.success) throw std::runtime_error(std::string(kSetupLearner) + " failed: " + srv.response.message);
}

void TrainerNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  FishState s;
  readOdometry(*msg, &s);
  feed_->addOdom(static_cast<std::int64_t>(msg->header.stamp.toNSec()), s);
}

void TrainerNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg) {
  FishState s;
  const std::string problem = readJointState(*msg, &s);
  if (problem.empty()) {
    feed_->addJoints(static_cast<std::int64_t>(msg->header.stamp.toNSec()), s);
  } else if (feed_->collecting()) {
    ROS_WARN_THROTTLE(5.0, "trainer: %s %s: skipped", joints_sub_.getTopic().c_str(), problem.c_str());
  }
}

void TrainerNode::onEnergy(const FishEnergy::ConstPtr& msg) {
  feed_->addEnergy(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg->energy);
}

void TrainerNode::onPowerMeter(const sensor_msgs::BatteryState::ConstPtr& msg) {
  const std::string why = feed_->addPower(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg->voltage,
                                          msg->current);
  if (why.empty()) {
    std::lock_guard<std::mutex> lock(meter_mutex_);
    meter_newest_ = std::max(meter_newest_, msg->header.stamp);
    return;
  }
  const std::string problem = "a fish/power_meter sample at " + std::to_string(msg->header.stamp.toSec()) +
                              " s is refused: " + why;
  ROS_ERROR_THROTTLE(1.0, "trainer: %s", problem.c_str());
  meterProblem(problem);  // on /diagnostics with the next second's status
}

void TrainerNode::meterProblem(const std::string& why) {
  std::lock_guard<std::mutex> lock(meter_mutex_);
  meter_problem_ = why;
  meter_problem_time_ = ros::Time::now();
}

void TrainerNode::publishMeterDiagnostics() {
  diagnostic_msgs::DiagnosticStatus st;
  st.name = "trainer: power meter";
  st.hardware_id = "fish/power_meter";
  const ros::Time now = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(meter_mutex_);
    if (!meter_problem_.empty() && (now - meter_problem_time_).toSec() < 5.0) {
      st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
      st.message = meter_problem_;
    } else if (meter_newest_.isZero()) {
      st.level = diagnostic_msgs::DiagnosticStatus::WARN;
      st.message = "no fish/power_meter sample yet";
    } else if ((now - meter_newest_).toSec() > params_.power_timeout) {
      st.level = diagnostic_msgs::DiagnosticStatus::WARN;
      st.message = "stale: the newest fish/power_meter sample is " + std::to_string((now - meter_newest_).toSec()) +
                   " s old (~power_timeout " + std::to_string(params_.power_timeout) + " s)";
    } else {
      st.level = diagnostic_msgs::DiagnosticStatus::OK;
      st.message = "fish/power_meter samples are fresh";
    }
  }
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = now;
  arr.status.push_back(st);
  diag_pub_.publish(arr);
}

bool TrainerNode::onStart(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (running_) {
    res.success = feed_->startWhileRunning();
    res.message = res.success ? "operator ready: episode starts" : "already training";
    return true;
  }
  res.success = !done_;
  res.message = done_ ? "training is complete" : "training started";
  if (!done_) startWorker();
  return true;
}

bool TrainerNode::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  res.success = running_;
  res.message = res.success ? "stopping after the current generation or episode; the checkpoint is the last finished phase"
                            : "not training";
  if (!res.success) return true;
  stop_ = true;
  feed_->wake();
  return true;
}

}  // namespace asc_fish
