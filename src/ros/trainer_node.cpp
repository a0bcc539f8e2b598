#include "asc_fish/ros/trainer_node.h"

#include <asc_fish/FilePath.h>
#include <asc_fish/FishEnergy.h>
#include <asc_fish/ResetSim.h>
#include <asc_fish/SetCpgParams.h>
#include <asc_fish/SetWorld.h>
#include <asc_fish/TrainerStatus.h>
#include <std_srvs/SetBool.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/training/checkpoint.h"
#include "asc_fish/core/training/train_tool.h"
#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/observation_noise_msg.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

const std::string kSource = ASC_FISH_SOURCE_DIR;
const char* kSimReset = "mujoco_fish_sim/reset";
const char* kSimPause = "mujoco_fish_sim/pause";
const char* kSimSetWorld = "mujoco_fish_sim/set_world";
const char* kSetNoise = "sac_compensator/set_observation_noise";
const char* kCpgSet = "cpg_global/set_params";
const char* kLoadPolicy = "sac_compensator/load_policy";
const char* kSavePolicy = "sac_compensator/save_policy";
const char* kSetLearning = "sac_compensator/set_learning";
const char* kSetActive = "sac_compensator/set_active";
const char* kSaveLearner = "sac_compensator/save_learner";
const char* kLoadLearner = "sac_compensator/load_learner";

}  // namespace

TrainerNode::Params TrainerNode::readParams(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  Params p;
  p.task_path = r.required<std::string>("task");
  p.train_config_path = r.get<std::string>("train_config", kSource + "/config/train.yaml");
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
  const std::string energy = r.get<std::string>("energy_source", p.real_fish ? "efforts" : "measured");
  if (energy == "measured") p.measured_energy = true;
  else if (energy == "efforts") p.measured_energy = false;
  else r.reject("energy_source", "= '" + energy + "' must be 'measured' (/fish/energy) or 'efforts' (from /fish/joint_states)");
  p.episode_timeout = r.inRange("episode_timeout", 300.0, 1e-3, 86400.0);
  p.service_wait = r.inRange("service_wait", p.service_wait, 1e-3, 3600.0);
  p.start_tolerance = r.inRange("start_tolerance", p.start_tolerance, 1e-6, 100.0);
  p.tracker_timeout = r.inRange("tracker_timeout", p.tracker_timeout, 1e-6, 10.0);
  if (p.real_fish && p.backend != Backend::kGraph) r.reject("real_fish", "= true needs ~backend graph");

  // The files: a missing or malformed one stops the node, naming the parameter and the file.
  try {
    p.task = loadTaskSpec(p.task_path);
  } catch (const std::exception& e) {
    r.reject("task", "= '" + p.task_path + "': " + e.what());
  }
  try {
    p.config = loadTrainConfig(p.train_config_path);
    if (p.seed >= 0) p.config.setSeed(static_cast<std::uint64_t>(p.seed));
    p.config.setThreads(p.threads);
    if (!randomisation.empty()) p.config.randomisation = randomisation;
    p.config.validate();
  } catch (const std::exception& e) {
    r.reject("train_config", "= '" + p.train_config_path + "': " + e.what());
  }
  try {
    p.initial = initialGait(p.init, p.config.seed);
  } catch (const std::exception& e) {
    r.reject("init", "= '" + p.init + "' (hand, random, random:N or a CPG parameter file): " + e.what());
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
  // The graph's sac_compensator learns with config/sac.yaml's observation and reward (the paper's).
  if (p.backend == Backend::kGraph && p.config.compensator.observation != "heading") {
    r.reject("train_config", "= '" + p.train_config_path + "': compensator.observation " + p.config.compensator.observation +
                               " trains with ~backend inproc only (the graph's sac_compensator learns on config/sac.yaml)");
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
    trainer_ = std::make_unique<Trainer>(*backend, params_.task, params_.config, params_.initial, params_.results_dir);
  } catch (const std::exception& e) {
    throw ParameterError("parameter " + pnh_.resolveName("results_dir") + " = '" + params_.results_dir + "': " + e.what());
  }
  pairer_ = std::make_unique<Pairer>(params_.measured_energy, kPairWindow);
  status_pub_ = nh_.advertise<TrainerStatus>("trainer/status", 100, true);
  target_pub_ = nh_.advertise<geometry_msgs::PointStamped>("fish/target", 1, true);
  odom_sub_ = nh_.subscribe("fish/odom", 1000, &TrainerNode::onOdom, this, ros::TransportHints().tcpNoDelay());
  joints_sub_ = nh_.subscribe("fish/joint_states", 1000, &TrainerNode::onJointStates, this, ros::TransportHints().tcpNoDelay());
  if (params_.measured_energy) {
    energy_sub_ = nh_.subscribe("fish/energy", 1000, &TrainerNode::onEnergy, this, ros::TransportHints().tcpNoDelay());
  }
  start_srv_ = pnh_.advertiseService("start", &TrainerNode::onStart, this);
  stop_srv_ = pnh_.advertiseService("stop", &TrainerNode::onStop, this);
  if (params_.real_fish) {
    next_srv_ = pnh_.advertiseService("next_episode", &TrainerNode::onNextEpisode, this);
    estop_pub_ = nh_.advertise<std_msgs::Bool>("fish/estop", 1, true);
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
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_progress_.episode = trainer_->episodes();
    last_progress_.total_episodes = plannedEpisodes(phases);
  }
  publishStatus("stopped");
}

TrainerNode::~TrainerNode() {
  stop_ = true;
  state_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void TrainerNode::run() {
  if (params_.autostart) startWorker();
  else ROS_INFO("trainer: waiting for ~start");
  ros::spin();
  stop_ = true;
  state_cv_.notify_all();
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
    if (done && params_.shutdown_when_done) ros::shutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("trainer: training failed: %s", e.what());
    failed_ = true;
    running_ = false;
    publishStatus("error");
    ros::shutdown();
  }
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

void TrainerNode::publishStatus(const std::string& state) {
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
  if (!ros::service::call(name, srv)) {
    if (required) throw std::runtime_error("call to " + name + " failed");
    ROS_WARN_THROTTLE(60.0, "trainer: call to %s failed", name.c_str());
    return false;
  }
  return true;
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

void TrainerNode::pauseSim(bool pause) {
  if (params_.real_fish || !ros::service::exists(kSimPause, false)) return;
  std_srvs::SetBool srv;
  srv.request.data = pause;
  ros::service::call(kSimPause, srv);
}

EpisodeMetrics TrainerNode::runEpisode(const CpgParams& params) {
  const bool required = params_.backend == Backend::kGraph;
  setCpgParams(params, required);
  GraphEpisode episode(params_.task, params_.measured_energy ? GraphEpisode::Energy::kMeasured
                                                             : GraphEpisode::Energy::kFromEfforts);
  publishTarget(episode.currentTarget());
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    received_.clear();
    pairer_->clear();
    skipped_ticks_ = 0;
    collecting_ = true;
    operator_ready_ = false;
  }
  ros::Time start;
  if (params_.real_fish) {
    std::unique_lock<std::mutex> lock(state_mutex_);
    waitForOperator(lock);
  } else {
    ResetSim srv;
    srv.request.x = params_.task.start.x + start_offset_.x;
    srv.request.y = params_.task.start.y + start_offset_.y;
    srv.request.yaw = params_.task.start.yaw + start_offset_.yaw;
    call(kSimReset, srv, true);
    if (!srv.response.success) throw std::runtime_error(std::string(kSimReset) + " failed: " + srv.response.message);
    start = srv.response.stamp;
    pauseSim(false);
  }
  const auto timeout = std::chrono::duration<double>(params_.episode_timeout);
  auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(state_mutex_);
  while (!episode.done()) {
    if (!state_cv_.wait_until(lock, deadline, [&] { return !received_.empty() || !ros::ok(); })) {
      collecting_ = false;
      lock.unlock();
      pauseSim(true);
      throw std::runtime_error("episode timed out after " + std::to_string(params_.episode_timeout) +
                               " s (wall) at t = " + std::to_string(episode.ticks() * 0.02) + " s: is the fish reporting?");
    }
    if (!ros::ok()) break;
    Received r = received_.front();
    received_.pop_front();
    if (!episode.started()) {
      if (params_.real_fish) {
        const double off = std::hypot(r.state.pose.x - params_.task.start.x, r.state.pose.y - params_.task.start.y);
        if (off > params_.start_tolerance) {
          ++refused_starts_;
          ROS_WARN("trainer: episode not scored: the fish starts at (%.2f, %.2f), %.2f m from the task's start "
                   "(start_tolerance %.2f m)", r.state.pose.x, r.state.pose.y, off, params_.start_tolerance);
          waitForOperator(lock);
          deadline = std::chrono::steady_clock::now() + timeout;
          continue;
        }
        start = r.stamp;
      }
      if (r.stamp < start) continue;  // a state from before the reset
      r.state.time = (r.stamp - start).toSec();
      episode.begin(r.state);
      continue;
    }
    r.state.time = (r.stamp - start).toSec();
    const int target_before = episode.task().currentIndex();
    if (episode.add(r.state) && episode.task().currentIndex() != target_before) {
      publishTarget(episode.currentTarget());
    }
  }
  collecting_ = false;
  received_.clear();
  lock.unlock();
  pauseSim(true);
  if (params_.real_fish) {  // hold the fish while the trainer thinks and the operator resets it
    std_msgs::Bool hold;
    hold.data = true;
    estop_pub_.publish(hold);
  }
  if (!episode.done()) throw std::runtime_error("shut down during an episode");
  if (skipped_ticks_ > 0) {
    ROS_WARN("trainer: %ld ticks of this episode were skipped (incomplete): its score is over %d ticks", skipped_ticks_,
             episode.ticks());
  }
  return episode.metrics();
}

void TrainerNode::waitForOperator(std::unique_lock<std::mutex>& lock) {
  std_msgs::Bool hold;
  hold.data = true;
  estop_pub_.publish(hold);
  operator_ready_ = false;
  ROS_WARN("trainer: the fish is held at the safe pose. Place it at the start (%.2f, %.2f, heading %.2f rad) "
           "and call %s for the next episode", params_.task.start.x, params_.task.start.y, params_.task.start.yaw,
           pnh_.resolveName("next_episode").c_str());
  std::printf("\n>>> place the fish at the start (%.2f, %.2f), then: rosservice call %s\n", params_.task.start.x,
              params_.task.start.y, pnh_.resolveName("next_episode").c_str());
  std::fflush(stdout);
  waiting_for_operator_ = true;
  publishStatus("waiting_for_operator");
  state_cv_.wait(lock, [&] { return operator_ready_ || stop_ || !ros::ok(); });
  waiting_for_operator_ = false;
  if (!operator_ready_) throw std::runtime_error("stopped while waiting for the operator");
  publishStatus("running");
  received_.clear();
  hold.data = false;
  estop_pub_.publish(hold);
}

bool TrainerNode::onNextEpisode(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  res.success = waiting_for_operator_ && !operator_ready_;
  res.message = res.success ? "operator ready: the episode starts" : "no episode is waiting for the operator";
  if (res.success) {
    operator_ready_ = true;
    state_cv_.notify_all();
  }
  return true;
}

void TrainerNode::setLearning(bool on) {
  std_srvs::SetBool srv;
  srv.request.data = on;
  call(kSetLearning, srv, true);
  if (!srv.response.success) throw std::runtime_error(std::string(kSetLearning) + " refused: " + srv.response.message);
}

void TrainerNode::setCompensating(bool on) {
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
  // On resume the node may be starting together with sac_compensator: give it time to appear.
  if (!ros::service::waitForService(service, ros::Duration(30.0))) {
    throw std::runtime_error(std::string("service ") + service + " is not available");
  }
  call(service, srv, true);
  if (!srv.response.success) throw std::runtime_error(std::string(service) + " failed: " + srv.response.message);
}

void TrainerNode::savePolicy(const std::string& path) { fileCall(kSavePolicy, path); }
void TrainerNode::loadPolicy(const std::string& path) { fileCall(kLoadPolicy, path); }
void TrainerNode::saveLearner(const std::string& path) { fileCall(kSaveLearner, path); }
void TrainerNode::loadLearner(const std::string& path) { fileCall(kLoadLearner, path); }

void TrainerNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (params_.real_fish) {
    tracker_ = msg;
    return;
  }
  pairer_->addOdom(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg);
  handOnTicks();
}

void TrainerNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (params_.real_fish) {
    // The driver's joint states are the ticks; the tracker's pose is the newest one, if fresh.
    if (tracker_ && std::abs((msg->header.stamp - tracker_->header.stamp).toSec()) <= params_.tracker_timeout) {
      pair(*tracker_, *msg, 0.0);
    } else if (collecting_) {
      ++skipped_ticks_;
      ROS_WARN_THROTTLE(5.0, "trainer: no fish/odom within %.2f s of the joint states at %.3f s: tick skipped",
                        params_.tracker_timeout, msg->header.stamp.toSec());
    }
    return;
  }
  pairer_->addJoints(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg);
  handOnTicks();
}

void TrainerNode::onEnergy(const FishEnergy::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  pairer_->addEnergy(static_cast<std::int64_t>(msg->header.stamp.toNSec()), msg->energy);
  handOnTicks();
}

void TrainerNode::handOnTicks() {
  // Paired by stamp and handed on in stamp order (GraphEpisode skips a tick older than the last it
  // scored); core StampPairer says which ticks can no longer be complete.
  std::vector<Pairer::Tick> ready;
  std::vector<Pairer::Skipped> skipped;
  pairer_->take(&ready, &skipped);
  for (const Pairer::Skipped& k : skipped) {
    if (!collecting_) continue;
    ++skipped_ticks_;
    ROS_WARN_THROTTLE(5.0, "trainer: the tick at %.3f s came without %s%s%s: skipped", k.stamp * 1e-9,
                      k.odom ? "" : "fish/odom ", k.joints ? "" : "fish/joint_states ",
                      k.energy || !params_.measured_energy ? "" : "fish/energy (no simulator? set energy_source:=efforts)");
  }
  for (const Pairer::Tick& t : ready) pair(*t.odom, *t.joints, t.energy);
}

void TrainerNode::pair(const nav_msgs::Odometry& odom, const sensor_msgs::JointState& js, double energy) {
  if (!collecting_) return;
  Received r;
  r.stamp = js.header.stamp;
  const std::string problem = readJointState(js, &r.state);
  if (!problem.empty()) {
    ROS_WARN_THROTTLE(5.0, "trainer: /fish/joint_states %s: skipped", problem.c_str());
    return;
  }
  r.state.energy = energy;
  readOdometry(odom, &r.state);
  // Non-finite values pass on: the core Task ends the episode as diverged on them.
  received_.push_back(r);
  state_cv_.notify_all();
}

bool TrainerNode::onStart(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (running_) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (params_.real_fish && collecting_) {
      operator_ready_ = true;
      state_cv_.notify_all();
      res.success = true;
      res.message = "operator ready: episode starts";
      return true;
    }
    res.success = false;
    res.message = "already training";
    return true;
  }
  if (done_) {
    res.success = false;
    res.message = "training is complete";
    return true;
  }
  startWorker();
  res.success = true;
  res.message = "training started";
  return true;
}

bool TrainerNode::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (!running_) {
    res.success = false;
    res.message = "not training";
    return true;
  }
  stop_ = true;
  state_cv_.notify_all();
  res.success = true;
  res.message = "stopping after the current generation or episode; the checkpoint is the last finished phase";
  return true;
}

}  // namespace asc_fish
