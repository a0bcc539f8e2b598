#include "asc_fish/core/training/asc_trainer.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/cpg/cpg_search.h"
#include "asc_fish/core/util/thread_pool.h"

namespace asc_fish {
namespace fs = std::filesystem;
namespace {

// 2: the checkpoint holds the whole compensator learner (learner_N.bin), not only its policy.
// 3: it also holds the best verified controller (best_*, checkpoint/best_policy_<phase>.bin).
constexpr int kCheckpointFormat = 3;

JointVector toJoints(const Eigen::VectorXd& v) {
  JointVector j;
  for (int i = 0; i < kNumJoints; ++i) j[i] = v[i];
  return j;
}

std::string num(double v) {
  if (!std::isfinite(v)) return v > 0 ? "Infinity" : (v < 0 ? "-Infinity" : "NaN");
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

YAML::Node paramsYaml(const CpgParams& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  const CpgVector v = p.toVector();
  for (int i = 0; i < v.size(); ++i) n.push_back(v[i]);
  return n;
}

CpgParams paramsFromYaml(const YAML::Node& n) {
  Eigen::VectorXd v(kNumCpgParams);
  for (int i = 0; i < kNumCpgParams; ++i) v[i] = n[i].as<double>();
  return CpgParams::fromVector(v);
}

}  // namespace

TrainerProgress trainerProgress(const Phase& phase, int phase_index, const std::vector<Phase>& phases, long episodes,
                                double score, const EpisodeMetrics& m, double elapsed_s) {
  TrainerProgress p;
  p.phase = &phase;
  p.phase_index = phase_index;
  p.num_phases = static_cast<int>(phases.size());
  p.episode = episodes;
  p.total_episodes = plannedEpisodes(phases);
  p.score = score;
  p.speed_mps = m.speed_mps;
  p.energy_j = m.energy_j;
  p.elapsed_s = elapsed_s;
  p.eta_s = episodes > 0 ? elapsed_s / episodes * (p.total_episodes - episodes) : 0.0;
  return p;
}

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

YAML::Node metricsYaml(const EpisodeMetrics& m) {
  YAML::Node n;
  n["score"] = m.score;
  n["speed_mps"] = m.speed_mps;
  n["energy_j"] = m.energy_j;
  n["energy_per_m"] = std::isfinite(m.energy_per_m) ? m.energy_per_m : 1e300;
  n["deviation_pct"] = m.deviation_pct;
  n["success"] = m.success;
  n["steps"] = m.steps;
  n["duration_s"] = m.duration_s;
  n["progress_m"] = m.progress_m;
  return n;
}

EpisodeMetrics metricsFromYaml(const YAML::Node& n) {
  EpisodeMetrics m;
  m.score = n["score"].as<double>();
  m.speed_mps = n["speed_mps"].as<double>();
  m.energy_j = n["energy_j"].as<double>();
  m.energy_per_m = n["energy_per_m"].as<double>();
  if (m.energy_per_m >= 1e300) m.energy_per_m = INFINITY;
  m.deviation_pct = n["deviation_pct"].as<double>();
  m.success = n["success"].as<bool>();
  m.steps = n["steps"].as<int>();
  m.duration_s = n["duration_s"].as<double>();
  m.progress_m = n["progress_m"].as<double>();
  return m;
}

double esFitness(const EpisodeMetrics& m) { return m.score; }

std::string metricsJson(const EpisodeMetrics& m) {
  std::ostringstream s;
  s << "{\"speed_mps\": " << num(m.speed_mps) << ", \"energy_j\": " << num(m.energy_j)
    << ", \"energy_per_m\": " << (std::isfinite(m.energy_per_m) ? num(m.energy_per_m) : "null")
    << ", \"deviation_pct\": " << num(m.deviation_pct) << ", \"success\": " << (m.success ? "true" : "false")
    << ", \"score\": " << num(m.score) << ", \"duration_s\": " << num(m.duration_s) << ", \"steps\": " << m.steps
    << "}";
  return s.str();
}

void writeEpisodesCsv(const std::string& path, const std::vector<EpisodeRow>& rows) {
  std::ostringstream s;
  s << "episode,phase,round,module,score,speed_mps,energy_j,energy_per_m,deviation_pct,success,steps,fitness\n"
    << std::setprecision(9);
  for (const EpisodeRow& r : rows) {
    const EpisodeMetrics& m = r.metrics;
    s << r.episode << "," << r.phase << "," << r.round << "," << toString(r.module) << "," << m.score << ","
      << m.speed_mps << "," << m.energy_j << "," << (std::isfinite(m.energy_per_m) ? m.energy_per_m : 1e300) << ","
      << m.deviation_pct << "," << (m.success ? 1 : 0) << "," << m.steps << "," << r.fitness << "\n";
  }
  writeFileAtomically(path, s.str());
}

std::vector<EpisodeRow> readEpisodesCsv(const std::string& path, long max_rows) {
  std::vector<EpisodeRow> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line) && static_cast<long>(rows.size()) < max_rows) {
    const auto f = split(line);
    if (f.size() < 12) throw std::runtime_error("checkpoint episodes.csv is truncated");
    EpisodeRow r;
    r.episode = std::stol(f[0]);
    r.phase = f[1];
    r.round = std::stoi(f[2]);
    r.module = f[3] == "cpg" ? Module::kCpg : Module::kCompensator;
    r.metrics.score = std::stod(f[4]);
    r.metrics.speed_mps = std::stod(f[5]);
    r.metrics.energy_j = std::stod(f[6]);
    r.metrics.energy_per_m = std::stod(f[7]);
    r.metrics.deviation_pct = std::stod(f[8]);
    r.metrics.success = f[9] == "1";
    r.metrics.steps = std::stoi(f[10]);
    r.fitness = std::stod(f[11]);
    rows.push_back(r);
  }
  return rows;
}

AscTrainer::AscTrainer(const FishSim& sim, const TaskSpec& task, const TrainConfig& config, const CpgParams& initial,
                       const std::string& results_dir)
    : sim_(sim), task_(task), config_(config), dir_(results_dir), initial_(initial), params_(initial) {
  task_.validate();
  config_.validate();
  initial_.validate();
  config_.compensator.obs_dim = kCompensatorObsDim;
  config_.compensator.act_dim = kNumJoints;
  phases_ = buildSchedule(config_);
  compensator_ = makeCompensator(config_.compensator);
  // The rollouts apply the servo_mux's arithmetic (config/servo_mux.yaml's values); its compensation
  // clamp is widened when the compensator's own scale is wider (the SAC-alone baseline).
  ServoMuxConfig mux;
  mux.compensation_limit = std::max(mux.compensation_limit, config_.compensator.action_scale);
  for (int w = 0; w < config_.threads; ++w) {
    rollouts_.push_back(std::make_unique<Rollout>(sim_, task_, HopfCpg::Options{}, mux));
  }
  if (!config_.randomisation.empty()) {
    std::ifstream f(config_.randomisation);
    if (!f) throw std::invalid_argument("randomisation file '" + config_.randomisation + "' cannot be read");
    std::ostringstream text;
    text << f.rdbuf();
    randomisation_text_ = text.str();
    randomiser_ = std::make_unique<WorldRandomiser>(loadRandomisationConfig(config_.randomisation),
                                                    worldParamsOf(*sim_.model()));
  }
  fs::create_directories(path("checkpoint"));
  resumed_ = loadCheckpoint();
}

AscTrainer::~AscTrainer() = default;

std::string AscTrainer::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

double AscTrainer::elapsed() const { return wall_before_ + (started_ > 0.0 ? steadySeconds() - started_ : 0.0); }

std::string AscTrainer::configFingerprint() const {
  std::ostringstream s;
  s << task_.name << "|" << task_.targets.size() << "|" << config_.rounds << "|" << config_.es0_generations << "|"
    << config_.es_generations << "|" << config_.compensator_episodes << "|" << config_.es.population << "|"
    << config_.es.sigma << "|" << config_.es0_search << "|" << config_.compensator.algorithm << "|" << config_.compensator.action_scale << "|"
    << config_.seed << "|" << config_.mode << "|" << cpgParamsToYaml(initial_);
  if (randomiser_) s << "|randomisation:" << randomisation_text_;
  return s.str();
}

std::unique_ptr<EpisodeWorld> AscTrainer::trainingWorld(long episodes) const {
  if (!randomiser_) return nullptr;
  return std::make_unique<EpisodeWorld>(randomiser_->draw(config_.seed, static_cast<std::uint64_t>(episodes)));
}

void AscTrainer::cloneCompensatorForWorkers() {
  // Each worker acts with its own copy: act() uses scratch buffers and is not shared across threads.
  const std::string tmp =
      path("checkpoint/workers_policy" + (split_ ? ".rank" + std::to_string(split_->rank()) : std::string()) + ".bin");
  compensator_->save(tmp);
  worker_compensators_.clear();
  for (int w = 0; w < config_.threads; ++w) {
    worker_compensators_.push_back(makeCompensator(config_.compensator));
    worker_compensators_.back()->load(tmp);
  }
  fs::remove(tmp);
}

RolloutResult AscTrainer::evaluate(const CpgParams& params, bool use_compensator, bool record_trajectory) {
  return evaluateWith(params, use_compensator ? compensator_.get() : nullptr, record_trajectory);
}

RolloutResult AscTrainer::evaluateWith(const CpgParams& params, Compensator* comp, bool record_trajectory) {
  Rollout::Options o;
  o.record_trajectory = record_trajectory;
  if (comp) {
    o.compensator = [comp](const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg) {
      return toJoints(comp->act(compensatorObservation(s, target, cpg), true));
    };
  }
  return rollouts_[0]->run(params, o);
}

bool AscTrainer::run(const TrainerProgressFn& progress, const std::atomic<bool>* stop, int max_phases,
                     const PhaseDoneFn& phase_done) {
  started_ = steadySeconds();
  int ran = 0;
  while (completed_ < static_cast<int>(phases_.size())) {
    if ((stop && *stop) || (max_phases >= 0 && ran >= max_phases)) {
      wall_before_ = elapsed();
      started_ = 0.0;
      return false;
    }
    const Phase& phase = phases_[completed_];
    if (phase.module == Module::kCpg) {
      runEsPhase(phase, completed_, progress, stop);
    } else {
      runCompensatorPhase(phase, completed_, progress, stop);
    }
    if (stop && *stop) {
      // The phase did not finish: its episodes are dropped, the run resumes at its start.
      wall_before_ = elapsed();
      started_ = 0.0;
      if (!loadCheckpoint()) {
        rows_.clear();
        episodes_ = 0;
        params_ = initial_;
        wall_before_ = 0.0;
      }
      return false;
    }
    if (phase.name == "es0") {
      after_es0_.present = true;
      after_es0_.metrics = evaluate(params_, false, false).metrics;
    }
    verifyPhase(phase);
    ++completed_;
    ++ran;
    writeCheckpoint();
    if (phase_done) phase_done(phase, params_, compensator_trained_ ? path("policy.bin") : "");
  }
  wall_before_ = elapsed();
  started_ = 0.0;
  writeResults();
  return true;
}

void AscTrainer::verifyPhase(const Phase& phase) {
  // The task's own verdict on the deterministic episode (compensator on its mean action): reached
  // the target, then the score ES maximises; a compensator round that lowers them does not reach
  // `final`.
  // Reaching the target comes first: task 2's 2.5 cm target can be missed by a controller whose
  // score is a hair higher (measured: es0 reached it, a later round scored more and missed it).
  const EpisodeMetrics m = evaluate(params_, compensator_trained_, false).metrics;
  const bool better = m.success != best_metrics_.success ? m.success : m.score > best_score_;
  if (best_phase_.empty() || better) {
    best_score_ = m.score;
    best_params_ = params_;
    best_phase_ = phase.name;
    best_uses_compensator_ = compensator_trained_;
    best_metrics_ = m;
    // One file per phase: a run killed before state.yaml names the new best still finds the old.
    if (compensator_trained_ && writesFiles()) compensator_->save(path("checkpoint/best_policy_" + phase.name + ".bin"));
  }
}

void AscTrainer::runEsPhase(const Phase& phase, int phase_index, const TrainerProgressFn& progress,
                            const std::atomic<bool>* stop) {
  EvolutionStrategy::Options o = config_.es;
  o.seed = config_.seed * 1000003ULL + static_cast<std::uint64_t>(phase_index);
  o.threads = 1;  // the search only proposes; the pool below evaluates
  CpgSearch search(params_.toVector(), o, esScanStages(config_, phase));
  ThreadPool pool(config_.threads);
  const bool with_comp = compensator_trained_;
  int generations = 0;
  while (generations < phase.units && !(stop && *stop)) {
    const std::vector<Eigen::VectorXd> batch = search.ask();
    std::vector<EpisodeMetrics> results(batch.size());
    const std::unique_ptr<EpisodeWorld> world = trainingWorld(episodes_);
    std::vector<int> mine;  // this process's candidates: all of them without a split
    for (int i = 0; i < static_cast<int>(batch.size()); ++i) {
      if (!split_ || split_->owns(i)) mine.push_back(i);
    }
    pool.parallelFor(static_cast<int>(mine.size()), [&](int j, int worker) {
      const int i = mine[j];
      Rollout::Options ro;
      ro.world = world.get();
      if (with_comp) {
        Compensator* comp = worker_compensators_[worker].get();
        ro.compensator = [comp](const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg) {
          return toJoints(comp->act(compensatorObservation(s, target, cpg), true));
        };
      }
      results[i] = rollouts_[worker]->run(CpgParams::fromVector(batch[i]), ro).metrics;
    });
    if (split_) split_->exchange(results);
    std::vector<double> fitness(batch.size());
    long best_index = -1;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      EpisodeRow row;
      row.episode = ++episodes_;
      row.phase = phase.name;
      row.round = phase.round;
      row.module = Module::kCpg;
      row.metrics = results[i];
      row.fitness = fitness[i] = esFitness(results[i]);
      rows_.push_back(row);
      if (i < static_cast<std::size_t>(o.population) || search.scanning()) {
        const long index = static_cast<long>(rows_.size()) - 1;
        if (best_index < 0 || row.fitness > rows_[best_index].fitness) best_index = index;
      }
    }
    search.tell(fitness);
    ++generations;
    if (progress && best_index >= 0) {
      progress(trainerProgress(phase, phase_index, phases_, episodes_, rows_[best_index].fitness,
                               rows_[best_index].metrics, elapsed()));
    }
  }
  params_ = CpgParams::fromVector(search.best());
}

void AscTrainer::runCompensatorPhase(const Phase& phase, int phase_index, const TrainerProgressFn& progress,
                                     const std::atomic<bool>* stop) {
  Rollout& rollout = *rollouts_[0];
  Compensator& comp = *compensator_;
  for (int e = 0; e < phase.units && !(stop && *stop); ++e) {
    Eigen::VectorXd p_obs, p_act;
    bool pending = false;
    double episode_return = 0.0;
    const std::unique_ptr<EpisodeWorld> world = trainingWorld(episodes_);
    Rollout::Options ro;
    ro.world = world.get();
    ro.compensator = [&](const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg) {
      p_obs = compensatorObservation(s, target, cpg);
      p_act = comp.act(p_obs, false);
      pending = true;
      return toJoints(p_act);
    };
    ro.on_tick = [&](const RolloutTick& tick) {
      const double r = tick.task.reward.reward;
      episode_return += r;
      if (pending) {
        // Reaching the target or diverging ends the episode; the time limit only truncates it.
        const bool terminal = tick.task.done && tick.task.reason != DoneReason::kTimeLimit;
        const Eigen::VectorXd next =
            compensatorObservation(*tick.after, rollout.task().currentTarget(), tick.cpg_command);
        comp.observe(p_obs, p_act, r, next, terminal);
        pending = false;
      }
      for (int u = 0; u < config_.updates_per_tick; ++u) comp.update();
    };
    const RolloutResult result = rollout.run(params_, ro);
    EpisodeRow row;
    row.episode = ++episodes_;
    row.phase = phase.name;
    row.round = phase.round;
    row.module = Module::kCompensator;
    row.metrics = result.metrics;
    row.fitness = episode_return;
    rows_.push_back(row);
    if (progress) {
      progress(trainerProgress(phase, phase_index, phases_, episodes_, esFitness(result.metrics), result.metrics,
                               elapsed()));
    }
  }
  compensator_trained_ = true;
  cloneCompensatorForWorkers();
}

void AscTrainer::writeCheckpoint() {
  if (!writesFiles()) return;
  YAML::Node state;
  state["format"] = kCheckpointFormat;
  state["fingerprint"] = configFingerprint();
  state["completed_phases"] = completed_;
  state["episodes"] = episodes_;
  state["wall_clock_s"] = elapsed();
  state["compensator_trained"] = compensator_trained_;
  state["cpg_params"] = paramsYaml(params_);
  if (after_es0_.present) state["after_es0"] = metricsYaml(after_es0_.metrics);
  state["best_phase"] = best_phase_;
  state["best_score"] = best_score_;
  state["best_uses_compensator"] = best_uses_compensator_;
  state["best_params"] = paramsYaml(best_params_);
  state["best_metrics"] = metricsYaml(best_metrics_);
  Compensator* c = compensator_.get();
  SaveFileFn save_learner, save_policy;
  if (compensator_trained_) {
    save_learner = [c](const std::string& p) { c->saveLearner(p); };
    save_policy = [c](const std::string& p) { c->save(p); };
  }
  writePhaseCheckpoint(dir_, state, completed_, rows_, params_, phases_[completed_ - 1].name, save_learner, save_policy);
}

YAML::Node readPhaseCheckpoint(const std::string& dir, const std::string& fingerprint, int format,
                               const std::string& another) {
  const std::string state_path = (fs::path(dir) / "checkpoint/state.yaml").string();
  if (!fs::exists(state_path)) return YAML::Node();
  YAML::Node state;
  try {
    state = YAML::LoadFile(state_path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read checkpoint '" + state_path + "': " + e.what());
  }
  if (!state["fingerprint"] || state["fingerprint"].as<std::string>() != fingerprint) {
    throw std::runtime_error("results folder '" + dir + "' holds a checkpoint of " + another +
                             ": give another results_dir or delete it");
  }
  // Another run's checkpoint is named as such whatever its format; this run's in an older format
  // cannot be resumed.
  if (!state["format"] || state["format"].as<int>() != format) {
    throw std::runtime_error("checkpoint '" + state_path + "' has another format version (an older asc_fish wrote "
                             "it): give another results_dir or delete it");
  }
  return state;
}

std::vector<EpisodeRow> readCheckpointRows(const std::string& dir, long episodes) {
  std::vector<EpisodeRow> rows = readEpisodesCsv((fs::path(dir) / "checkpoint/episodes.csv").string(), episodes);
  if (static_cast<long>(rows.size()) != episodes) {
    throw std::runtime_error("checkpoint episodes.csv holds fewer rows than state.yaml counts");
  }
  return rows;
}

void writePhaseCheckpoint(const std::string& dir, YAML::Node& state, int completed, const std::vector<EpisodeRow>& rows,
                          const CpgParams& params, const std::string& phase_name, const SaveFileFn& save_learner,
                          const SaveFileFn& save_policy) {
  const auto path = [&dir](const std::string& name) { return (fs::path(dir) / name).string(); };
  if (save_learner) {
    const std::string learner = "learner_" + std::to_string(completed) + ".bin";
    save_learner(path("checkpoint/" + learner));
    state["learner"] = learner;
  }
  writeEpisodesCsv(path("checkpoint/episodes.csv"), rows);
  YAML::Emitter out;
  out << state;
  writeFileAtomically(path("checkpoint/state.yaml"), std::string(out.c_str()) + "\n");
  for (const auto& entry : fs::directory_iterator(path("checkpoint"))) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("learner_", 0) == 0 && (!state["learner"] || name != state["learner"].as<std::string>())) {
      fs::remove(entry.path());
    }
  }
  saveCpgParams(path("cpg_params.yaml"), params, "CPG parameters after phase " + phase_name);
  if (save_policy) save_policy(path("policy.bin"));
  writeEpisodesCsv(path("episodes.csv"), rows);
}

bool AscTrainer::loadCheckpoint() {
  const YAML::Node state =
      readPhaseCheckpoint(dir_, configFingerprint(), kCheckpointFormat, "another task, config or initial gait");
  if (state.IsNull()) return false;
  completed_ = state["completed_phases"].as<int>();
  episodes_ = state["episodes"].as<long>();
  wall_before_ = state["wall_clock_s"].as<double>();
  compensator_trained_ = state["compensator_trained"].as<bool>();
  params_ = paramsFromYaml(state["cpg_params"]);
  after_es0_.present = static_cast<bool>(state["after_es0"]);
  if (after_es0_.present) after_es0_.metrics = metricsFromYaml(state["after_es0"]);
  best_phase_ = state["best_phase"].as<std::string>();
  best_score_ = state["best_score"].as<double>();
  best_uses_compensator_ = state["best_uses_compensator"].as<bool>();
  best_params_ = paramsFromYaml(state["best_params"]);
  best_metrics_ = metricsFromYaml(state["best_metrics"]);
  if (compensator_trained_) {
    compensator_->loadLearner(path("checkpoint/" + state["learner"].as<std::string>()));
    cloneCompensatorForWorkers();
  }
  rows_ = readCheckpointRows(dir_, episodes_);
  return true;
}

void AscTrainer::writeResults() {
  if (!writesFiles()) return;
  fs::create_directories(path("initial"));
  fs::create_directories(path("final"));
  const RolloutResult initial = evaluate(initial_, false, true);
  writeTrajectoryCsv(path("initial/trajectory.csv"), initial.trajectory);
  // `final` is the best verified controller (verifyPhase), not necessarily the last phase's.
  std::unique_ptr<Compensator> best_comp;
  if (best_uses_compensator_) {
    best_comp = makeCompensator(config_.compensator);
    best_comp->load(path("checkpoint/best_policy_" + best_phase_ + ".bin"));
  }
  const RolloutResult final_cpg = evaluateWith(best_params_, nullptr, true);
  writeTrajectoryCsv(path("final/trajectory_cpg_only.csv"), final_cpg.trajectory);
  const RolloutResult final_asc = best_comp ? evaluateWith(best_params_, best_comp.get(), true) : final_cpg;
  writeTrajectoryCsv(path("final/trajectory.csv"), final_asc.trajectory);
  const RolloutResult last = evaluate(params_, compensator_trained_, false);
  saveCpgParams(path("cpg_params.yaml"), best_params_,
                "the best verified controller's CPG (phase " + best_phase_ + ")");
  // policy.bin is the best controller's policy; when that controller is CPG alone (es0 was best)
  // the last trained policy stays in policy.bin and summary.json says final_uses_compensator false.
  if (best_comp) best_comp->save(path("policy.bin"));
  std::ofstream(path("task.yaml")) << taskSpecToYaml(task_);
  std::ostringstream s;
  s << "{\n  \"task\": \"" << task_.name << "\",\n  \"initial\": " << metricsJson(initial.metrics)
    << ",\n  \"after_es\": " << (after_es0_.present ? metricsJson(after_es0_.metrics) : "null")
    << ",\n  \"final\": " << metricsJson(final_asc.metrics)
    << ",\n  \"final_cpg_only\": " << metricsJson(final_cpg.metrics)
    << ",\n  \"final_phase\": \"" << best_phase_ << "\",\n  \"final_uses_compensator\": "
    << (best_uses_compensator_ ? "true" : "false") << ",\n  \"last_phase\": " << metricsJson(last.metrics)
    << ",\n  \"es0_search\": \"" << config_.es0_search << "\",\n  \"episodes\": " << episodes_
    << ",\n  \"planned_episodes\": " << plannedEpisodes(phases_) << ",\n  \"wall_clock_s\": " << num(wall_before_)
    << ",\n  \"phases\": [";
  for (size_t i = 0; i < phases_.size(); ++i) s << (i ? ", " : "") << "\"" << phases_[i].name << "\"";
  s << "],\n  \"algorithm\": \"" << config_.compensator.algorithm << "\",\n  \"k_l\": "
    << num(config_.compensator.action_scale) << ",\n  \"seed\": " << config_.seed << ",\n  \"threads\": " << config_.threads
    << "\n}\n";
  writeFileAtomically(path("summary.json"), s.str());
}

}  // namespace asc_fish
