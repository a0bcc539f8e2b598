#include "asc_fish/core/training/trainer.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "asc_fish/core/cpg/cpg_search.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/training/checkpoint.h"
#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/stopped.h"

namespace asc_fish {
namespace fs = std::filesystem;
namespace {

bool stopped(const std::atomic<bool>* stop) { return stop && *stop; }

std::string emit(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return out.c_str();
}

// A path inside a JSON string.
std::string jsonText(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Trainer::Trainer(EpisodeBackend& backend, const TaskSpec& task, const TrainConfig& config, const CpgParams& initial,
                 const std::string& results_dir, const FinetuneSource& from)
    : backend_(backend), task_(task), config_(config), dir_(results_dir), initial_(initial), params_(initial), from_(from) {
  task_.validate();
  config_.validate();
  if (config_.verify_worlds > 0 && config_.randomisation.empty()) {
    throw std::invalid_argument("verify_worlds = " + std::to_string(config_.verify_worlds) +
                                " needs a randomisation file (its worlds are drawn from it)");
  }
  if (config_.compensator_collectors > 1 && !backend_.collects()) {
    throw std::invalid_argument("compensator_collectors = " + std::to_string(config_.compensator_collectors) +
                                " needs a backend that collects episodes in parallel (inproc); the " +
                                backend_.name() + " backend runs one at a time");
  }
  if (config_.tracker && !backend_.emulatesTracker()) {
    throw std::invalid_argument("tracker = true steers in-process episodes on an emulated tank tracker; the " +
                                backend_.name() + " backend's episodes are steered on the fish's own: leave it out");
  }
  initial_.validate();
  config_.compensator.obs_dim = observationDim(config_.compensator.observation);
  config_.compensator.act_dim = kNumJoints;
  YAML::Node fingerprint = runFingerprint(backend_.name(), config_, task_, initial_, backend_.modelHash());
  if (!from_.empty()) fingerprint["init_from"] = finetuneFingerprint(from_);
  fingerprint_ = emit(fingerprint);
  phases_ = buildSchedule(config_);
  fs::create_directories(path("checkpoint"));
  resumed_ = loadCheckpoint();
  if (!resumed_) startAfresh();
}

void Trainer::applyStart() {
  // The learner first (buffer, temperature, counters), then the best policy's networks over it:
  // the folder's policy.bin is its best verified controller's, its learner the last phase's.
  if (!from_.learner_file.empty()) backend_.loadLearner(from_.learner_file);
  if (!from_.policy_file.empty()) backend_.loadPolicy(from_.policy_file);
  start_pending_ = false;
}

std::string Trainer::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

double Trainer::elapsed() const { return wall_before_ + (started_ > 0.0 ? steadySeconds() - started_ : 0.0); }

void Trainer::pauseClock() {
  wall_before_ = elapsed();
  started_ = 0.0;
}

bool Trainer::run(const TrainerProgressFn& progress, const std::atomic<bool>* stop, int max_phases,
                  const PhaseDoneFn& phase_done) {
  started_ = steadySeconds();
  int ran = 0;
  if (start_pending_) applyStart();
  if (!from_.empty() && completed_ == 0 && best_phase_.empty()) verify("init");
  while (completed_ < static_cast<int>(phases_.size())) {
    if (stopped(stop) || (max_phases >= 0 && ran >= max_phases)) {
      pauseClock();
      return false;
    }
    const Phase& phase = phases_[completed_];
    bool finished = false;
    try {
      finished = phase.module == Module::kCpg ? runEsPhase(phase, progress, stop)
                                              : runCompensatorPhase(phase, progress, stop);
    } catch (const Stopped&) {
      finished = false;  // stopped inside an episode's start (a swim back, the operator's wait)
    }
    if (!finished || stopped(stop)) {
      // The phase did not finish: its episodes are dropped, the next run() starts it again.
      pauseClock();
      if (!loadCheckpoint()) startAfresh();
      return false;
    }
    verify(phase.name);
    ++completed_;
    ++ran;
    writeCheckpoint();
    if (phase_done) phase_done(phase, params_, compensator_trained_ ? path("policy.bin") : "");
  }
  pauseClock();
  writeResults();
  return true;
}

void Trainer::addRow(const Phase& phase, const EpisodeMetrics& m, double fitness) {
  EpisodeRow row;
  row.episode = ++episodes_;
  row.phase = phase.name;
  row.round = phase.round;
  row.module = phase.module;
  row.metrics = m;
  row.fitness = fitness;
  rows_.push_back(row);
}

void Trainer::report(const TrainerProgressFn& progress, const Phase& phase, double score,
                     const EpisodeMetrics& m) const {
  if (!progress) return;
  TrainerProgress p;
  p.phase = &phase;
  p.phase_index = completed_;
  p.num_phases = static_cast<int>(phases_.size());
  p.episode = episodes_;
  p.total_episodes = plannedEpisodes(phases_);
  p.score = score;
  p.speed_mps = m.speed_mps;
  p.energy_j = m.energy_j;
  p.elapsed_s = elapsed();
  p.eta_s = episodes_ > 0 ? p.elapsed_s / episodes_ * (p.total_episodes - episodes_) : 0.0;
  progress(p);
}

bool Trainer::runEsPhase(const Phase& phase, const TrainerProgressFn& progress, const std::atomic<bool>* stop) {
  EvolutionStrategy::Options o = config_.es;
  o.seed = config_.seed * 1000003ULL + static_cast<std::uint64_t>(completed_);
  o.threads = 1;  // the search only proposes; the backend evaluates
  CpgSearch search(params_.toVector(), o, esScanStages(config_, phase));
  for (int g = 0; g < phase.units; ++g) {
    if (stopped(stop)) return false;
    const std::vector<Eigen::VectorXd> batch = search.ask();
    std::vector<CpgParams> candidates;
    for (const Eigen::VectorXd& x : batch) candidates.push_back(CpgParams::fromVector(x));
    const std::vector<EpisodeMetrics> results =
        backend_.evaluateCandidates(candidates, compensator_trained_, episodes_, stop);
    if (results.size() < batch.size()) return false;
    // Progress shows the population's best (the mean is evaluated too, but it is not a candidate);
    // while scanning, every evaluation is one.
    const std::size_t reported = search.scanning() ? batch.size() : static_cast<std::size_t>(o.population);
    std::vector<double> fitness;
    std::size_t best = 0;
    for (std::size_t i = 0; i < results.size(); ++i) {
      fitness.push_back(esFitness(results[i]));
      addRow(phase, results[i], fitness[i]);
      if (i < reported && fitness[i] > fitness[best]) best = i;
    }
    search.tell(fitness);
    report(progress, phase, fitness[best], results[best]);
  }
  params_ = CpgParams::fromVector(search.best());
  return true;
}

bool Trainer::runCompensatorPhase(const Phase& phase, const TrainerProgressFn& progress,
                                  const std::atomic<bool>* stop) {
  // The learner as the phase starts: saved by the first attempt, loaded by a later one (after a
  // stop or a kill mid-phase), so no transition or update of a dropped attempt leaks into the
  // phase. Named by the run's fingerprint: another run's leftover is never taken for this one's.
  // Another process than 0 keeps its own (same bits): it never waits for, or races, process 0's.
  const std::string rank = writesFiles() ? std::string() : ".rank" + std::to_string(split_->rank());
  const std::string start = path("checkpoint/phase_start_learner_" + std::to_string(completed_) + "_" +
                                 contentHash(fingerprint_) + rank + ".bin");
  if (fs::exists(start)) {
    backend_.loadLearner(start);
  } else {
    backend_.saveLearner(start + ".tmp");
    fs::rename(start + ".tmp", start);
  }
  const int collectors = config_.compensator_collectors;
  for (int e = 0; e < phase.units; e += collectors) {
    if (stopped(stop)) return false;
    std::vector<EpisodeMetrics> batch;
    if (collectors == 1) {
      batch.push_back(backend_.runCompensatorEpisode(params_, true, episodes_));
    } else {
      batch = backend_.collectCompensatorEpisodes(params_, episodes_, std::min(collectors, phase.units - e));
    }
    for (const EpisodeMetrics& m : batch) {
      addRow(phase, m, m.total_reward);
      report(progress, phase, esFitness(m), m);
    }
  }
  // Process 0's goes with its next checkpoint; another process writes no checkpoint.
  if (!writesFiles()) {
    std::error_code ignored;
    fs::remove(start, ignored);
  }
  compensator_trained_ = true;
  return true;
}

bool betterVerdict(const VerificationVerdict& a, const VerificationVerdict& b) {
  // a's rate against b's without division: x_a / n_a vs x_b / n_b.
  const auto cmp = [](int xa, int na, int xb, int nb) { return static_cast<long>(xa) * nb - static_cast<long>(xb) * na; };
  if (const long c = cmp(a.nominal_successes, a.nominal_episodes, b.nominal_successes, b.nominal_episodes)) return c > 0;
  if (const long c = cmp(a.successes, a.episodes, b.successes, b.episodes)) return c > 0;
  return a.mean_score > b.mean_score;
}

void Trainer::verify(const std::string& phase_name) {
  // The task's own verdict on the deterministic episode (compensator on its mean action): reached
  // the target first, then the score ES maximises. Task 2's 2.5 cm target can be missed by a
  // controller whose score is a hair higher (measured: es0 reached it, a later round scored more).
  // On a fish one episode cannot say it: the same controller's tank episodes have fallen on both
  // sides of that target (docs/sim_to_real.md), so there it runs verify_repeats times.
  const int repeats = backend_.deterministicEvaluation() ? 1 : config_.verify_repeats;
  std::vector<EpisodeMetrics> runs;
  VerificationVerdict v{repeats, 0, repeats, 0, 0.0};
  for (int r = 0; r < repeats; ++r) {
    runs.push_back(backend_.evaluate(params_, compensator_trained_, nullptr));
    verify_rows_.push_back({phase_name, -1, r + 1, runs.back()});
    v.nominal_successes += runs.back().success ? 1 : 0;
    v.mean_score += runs.back().score;
  }
  v.successes = v.nominal_successes;
  // The episode that stands for them (summary.json's final, last_phase): the median score.
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return runs[x].score < runs[y].score; });
  const EpisodeMetrics m = runs[order[(order.size() - 1) / 2]];
  last_metrics_ = m;
  if (phase_name == "es0") {  // the first phase: the CPG alone
    after_es0_.present = true;
    after_es0_.metrics = m;
  }
  // In the verification worlds too: the nominal world alone rewards a compensator that has nothing
  // to correct there with its energy cost only (docs/robustness.md).
  for (int k = 0; k < config_.verify_worlds; ++k) {
    const EpisodeMetrics w = backend_.evaluateInVerificationWorld(params_, compensator_trained_, k);
    verify_rows_.push_back({phase_name, k, 1, w});
    ++v.episodes;
    v.successes += w.success ? 1 : 0;
    v.mean_score += w.score;
  }
  v.mean_score /= v.episodes;
  last_verdict_ = v;
  if (best_phase_.empty() || betterVerdict(v, best_verdict_)) {
    best_verdict_ = v;
    best_params_ = params_;
    best_phase_ = phase_name;
    best_uses_compensator_ = compensator_trained_;
    best_metrics_ = m;
    // One file per phase: a run killed before state.yaml names the new best still finds the old.
    if (compensator_trained_ && writesFiles()) {
      backend_.savePolicy(path("checkpoint/best_policy_" + phase_name + ".bin"));
    }
  }
}

void Trainer::writeCheckpoint() {
  if (!writesFiles()) return;
  YAML::Node state;
  state["format"] = kCheckpointFormat;
  state["run"] = YAML::Load(fingerprint_);
  state["completed_phases"] = completed_;
  state["episodes"] = episodes_;
  state["wall_clock_s"] = elapsed();
  state["compensator_trained"] = compensator_trained_;
  state["cpg_params"] = YAML::Load(cpgParamsToYaml(params_));
  if (after_es0_.present) state["after_es0"] = metricsYaml(after_es0_.metrics);
  state["last_metrics"] = metricsYaml(last_metrics_);
  state["best_phase"] = best_phase_;
  state["best_uses_compensator"] = best_uses_compensator_;
  state["best_params"] = YAML::Load(cpgParamsToYaml(best_params_));
  state["best_metrics"] = metricsYaml(best_metrics_);
  state["best_verdict"]["episodes"] = best_verdict_.episodes;
  state["best_verdict"]["successes"] = best_verdict_.successes;
  state["best_verdict"]["mean_score"] = best_verdict_.mean_score;
  state["best_verdict"]["nominal_episodes"] = best_verdict_.nominal_episodes;
  state["best_verdict"]["nominal_successes"] = best_verdict_.nominal_successes;
  // In state.yaml, the commit point: a resume has exactly the completed phases' verifications.
  YAML::Node verifications(YAML::NodeType::Sequence);
  for (const VerificationRow& r : verify_rows_) {
    YAML::Node v;
    v["phase"] = r.phase;
    v["world"] = r.world;
    v["repeat"] = r.repeat;
    v["metrics"] = metricsYaml(r.metrics);
    verifications.push_back(v);
  }
  state["verifications"] = verifications;
  SaveFileFn save_learner, save_policy;
  if (compensator_trained_) {
    save_learner = [this](const std::string& p) { backend_.saveLearner(p); };
    save_policy = [this](const std::string& p) { backend_.savePolicy(p); };
  }
  writePhaseCheckpoint(dir_, state, completed_, rows_, params_, phases_[completed_ - 1].name, save_learner, save_policy);
  writeVerificationCsv(path("verification.csv"), verify_rows_);
}

bool Trainer::loadCheckpoint() {
  const YAML::Node state = readPhaseCheckpoint(dir_, YAML::Load(fingerprint_));
  if (state.IsNull()) return false;
  const std::string origin = path("checkpoint/state.yaml");
  completed_ = state["completed_phases"].as<int>();
  episodes_ = state["episodes"].as<long>();
  wall_before_ = state["wall_clock_s"].as<double>();
  compensator_trained_ = state["compensator_trained"].as<bool>();
  params_ = cpgParamsFromYaml(state["cpg_params"], origin);
  after_es0_.present = static_cast<bool>(state["after_es0"]);
  if (after_es0_.present) after_es0_.metrics = metricsFromYaml(state["after_es0"]);
  last_metrics_ = metricsFromYaml(state["last_metrics"]);
  best_phase_ = state["best_phase"].as<std::string>();
  best_uses_compensator_ = state["best_uses_compensator"].as<bool>();
  best_params_ = cpgParamsFromYaml(state["best_params"], origin);
  best_metrics_ = metricsFromYaml(state["best_metrics"]);
  verify_rows_.clear();
  if (const YAML::Node list = state["verifications"]) {  // none in a checkpoint of an earlier build
    for (const YAML::Node& v : list) {
      verify_rows_.push_back({v["phase"].as<std::string>(), v["world"].as<int>(), v["repeat"].as<int>(),
                              metricsFromYaml(v["metrics"])});
    }
  }
  if (const YAML::Node v = state["best_verdict"]) {
    // Without nominal counts (a build before verify_repeats): its one nominal episode, the best's.
    const int nominal = best_metrics_.success ? 1 : 0;
    best_verdict_ = {v["nominal_episodes"] ? v["nominal_episodes"].as<int>() : 1,
                     v["nominal_successes"] ? v["nominal_successes"].as<int>() : nominal, v["episodes"].as<int>(),
                     v["successes"].as<int>(), v["mean_score"].as<double>()};
  } else {  // a checkpoint of a build before verify_worlds: the nominal verdict of its best
    const int nominal = best_metrics_.success ? 1 : 0;
    best_verdict_ = {1, nominal, 1, nominal, best_metrics_.score};
  }
  if (compensator_trained_) backend_.loadLearner(path("checkpoint/" + state["learner"].as<std::string>()));
  // A fine-tune whose compensator has not acted yet still starts it from the folder's.
  start_pending_ = !from_.empty() && !compensator_trained_;
  rows_ = readCheckpointRows(dir_, episodes_);
  return true;
}

void Trainer::startAfresh() {
  // No checkpoint: everything as the constructor left it (the learner is untouched until the first
  // compensator phase, which restores it from its phase-start file).
  completed_ = 0;
  episodes_ = 0;
  wall_before_ = 0.0;
  compensator_trained_ = from_.compensating;
  start_pending_ = !from_.empty();
  params_ = initial_;
  rows_.clear();
  verify_rows_.clear();
  after_es0_ = EvaluationSet{};
  last_metrics_ = EpisodeMetrics{};
  best_params_ = CpgParams{};
  best_phase_.clear();
  best_uses_compensator_ = false;
  best_metrics_ = EpisodeMetrics{};
  best_verdict_ = last_verdict_ = VerificationVerdict{};
}

void Trainer::writeResults() {
  if (!writesFiles()) return;
  fs::create_directories(path("initial"));
  fs::create_directories(path("final"));
  std::vector<TrajectoryRow> trajectory;
  const auto writeTrajectory = [&](const std::string& name) {
    if (!trajectory.empty()) writeTrajectoryCsv(path(name), trajectory);
  };
  // A fine-tune's initial controller is its source's: the CPG with the source's compensator when
  // that acted (so `initial` is the source's `final` in the source's world).
  if (from_.compensating) backend_.loadPolicy(from_.policy_file);
  const EpisodeMetrics initial = backend_.evaluate(initial_, from_.compensating, &trajectory);
  writeTrajectory("initial/trajectory.csv");
  // `final` is the best verified controller (verifyPhase), not necessarily the last phase's.
  const EpisodeMetrics final_cpg = backend_.evaluate(best_params_, false, &trajectory);
  writeTrajectory("final/trajectory_cpg_only.csv");
  EpisodeMetrics final_asc = final_cpg;
  if (best_uses_compensator_) {
    // Nothing learns after this: the backend's compensator becomes the best one, as deployed.
    const std::string best_policy = path("checkpoint/best_policy_" + best_phase_ + ".bin");
    backend_.loadPolicy(best_policy);
    final_asc = backend_.evaluate(best_params_, true, &trajectory);
    fs::copy_file(best_policy, path("policy.bin"), fs::copy_options::overwrite_existing);
  }
  writeTrajectory("final/trajectory.csv");
  // policy.bin is the best controller's policy; when that controller is the CPG alone (es0 was
  // best) the last trained policy stays in policy.bin and final_uses_compensator says false.
  saveCpgParams(path("cpg_params.yaml"), best_params_, "the best verified controller's CPG (phase " + best_phase_ + ")");
  writeFileAtomically(path("task.yaml"), taskSpecToYaml(task_));
  std::ostringstream s;
  s << "{\n  \"task\": \"" << task_.name << "\",\n  \"backend\": \"" << backend_.name()
    << "\",\n  \"init_from\": \"" << jsonText(from_.dir)
    << "\",\n  \"initial\": " << metricsJson(initial)
    << ",\n  \"after_es\": " << (after_es0_.present ? metricsJson(after_es0_.metrics) : "null")
    << ",\n  \"final\": " << metricsJson(final_asc) << ",\n  \"final_cpg_only\": " << metricsJson(final_cpg)
    << ",\n  \"final_phase\": \"" << best_phase_
    << "\",\n  \"final_uses_compensator\": " << (best_uses_compensator_ ? "true" : "false")
    << ",\n  \"last_phase\": " << metricsJson(last_metrics_)
    << ",\n  \"verification\": {\"worlds\": " << config_.verify_worlds << ", \"final_successes\": " << best_verdict_.successes
    << ", \"final_episodes\": " << best_verdict_.episodes << ", \"final_mean_score\": " << jsonNumber(best_verdict_.mean_score)
    << ", \"repeats\": " << best_verdict_.nominal_episodes
    << ", \"final_nominal_successes\": " << best_verdict_.nominal_successes << "}" << ",\n  \"es0_search\": \"" << config_.es0_search
    << "\",\n  \"episodes\": " << episodes_ << ",\n  \"planned_episodes\": " << plannedEpisodes(phases_)
    << ",\n  \"wall_clock_s\": " << jsonNumber(wall_before_) << ",\n  \"phases\": [";
  for (std::size_t i = 0; i < phases_.size(); ++i) s << (i ? ", " : "") << "\"" << phases_[i].name << "\"";
  s << "],\n  \"algorithm\": \"" << config_.compensator.algorithm
    << "\",\n  \"k_l\": " << jsonNumber(config_.compensator.action_scale) << ",\n  \"seed\": " << config_.seed
    << ",\n  \"threads\": " << config_.threads << "\n}\n";
  writeFileAtomically(path("summary.json"), s.str());
}

}  // namespace asc_fish
