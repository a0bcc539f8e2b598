#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/training/inproc_backend.h"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/training/checkpoint.h"
#include "asc_fish/core/training/learning_episode.h"
#include "asc_fish/core/util/thread_pool.h"

namespace asc_fish {
namespace fs = std::filesystem;
namespace {

std::string compiledModelHash(const mjModel* m) {
  std::string bytes(static_cast<std::size_t>(mj_sizeModel(m)), '\0');
  mj_saveModel(m, nullptr, bytes.data(), static_cast<int>(bytes.size()));
  return contentHash(bytes);
}

}  // namespace

InprocBackend::InprocBackend(const FishSim& sim, const TaskSpec& task, const TrainConfig& config)
    : config_(config), model_hash_(compiledModelHash(sim.model())) {
  config_.compensator.obs_dim = observationDim(config_.compensator.observation);
  config_.compensator.act_dim = kNumJoints;
  compensator_ = makeCompensator(config_.compensator);
  // The rollouts apply the servo_mux's arithmetic (config/servo_mux.yaml's values); its compensation
  // clamp is widened when the compensator's own scale is wider (the SAC-alone baseline).
  ServoMuxConfig mux;
  mux.compensation_limit = std::max(mux.compensation_limit, config_.compensator.action_scale);
  for (int w = 0; w < config_.threads; ++w) {
    rollouts_.push_back(std::make_unique<Rollout>(sim, task, HopfCpg::Options{}, mux));
  }
  if (!config_.randomisation.empty()) {
    worlds_ = TrainingWorlds(config_.randomisation, config_.seed, worldParamsOf(*sim.model()));
  }
}

InprocBackend::~InprocBackend() = default;

void InprocBackend::refreshWorkerCopies() {
  if (!workers_stale_) return;
  // Per process (pid, and the rank: ranks on different hosts may share a pid and a temp folder).
  const std::string rank = split_ ? "_rank" + std::to_string(split_->rank()) : std::string();
  const fs::path tmp = fs::temp_directory_path() / ("asc_fish_workers_" + std::to_string(getpid()) + rank + "_" +
                                                    std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".bin");
  compensator_->save(tmp.string());
  worker_compensators_.clear();
  for (int w = 0; w < config_.threads; ++w) {
    worker_compensators_.push_back(makeCompensator(config_.compensator));
    worker_compensators_.back()->load(tmp.string());
  }
  fs::remove(tmp);
  workers_stale_ = false;
}

void InprocBackend::loadPolicy(const std::string& path) {
  compensator_->load(path);
  workers_stale_ = true;
}

void InprocBackend::loadLearner(const std::string& path) {
  compensator_->loadLearner(path);
  workers_stale_ = true;
}

std::vector<EpisodeMetrics> InprocBackend::evaluateCandidates(const std::vector<CpgParams>& candidates,
                                                              bool compensating, long first_episode,
                                                              const std::atomic<bool>*) {
  if (compensating) refreshWorkerCopies();
  std::vector<EpisodeMetrics> out(candidates.size());
  const std::unique_ptr<EpisodeWorld> world = worlds_.esGeneration(first_episode);
  std::vector<int> mine;  // this process's candidates: all of them without a split
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    if (!split_ || split_->owns(i)) mine.push_back(i);
  }
  ThreadPool pool(config_.threads);
  pool.parallelFor(static_cast<int>(mine.size()), [&](int j, int worker) {
    const int i = mine[j];
    Rollout::Options ro;
    ro.world = world.get();
    ro.start = config_.start.get();
    if (compensating) ro.compensator = actingOnMean(worker_compensators_[worker].get());
    out[i] = rollouts_[worker]->run(candidates[i], ro).metrics;
  });
  // Every process, stopping or not, takes part in every exchange: the split agrees the stop there.
  if (split_) split_->exchange(out);
  return out;
}

EpisodeMetrics InprocBackend::runCompensatorEpisode(const CpgParams& params, bool learn, long episode) {
  const std::unique_ptr<EpisodeWorld> world = worlds_.compensatorEpisode(episode);
  Rollout& rollout = *rollouts_[0];
  Rollout::Options ro;
  ro.world = world.get();
  ro.start = config_.start.get();
  if (!learn) {
    ro.compensator = actingOnMean(compensator_.get());
    return rollout.run(params, ro).metrics;
  }
  LearningEpisode learning(*compensator_, rollout, config_.updates_per_tick);
  learning.attach(&ro);
  workers_stale_ = true;
  return rollout.run(params, ro).metrics;
}

EpisodeMetrics InprocBackend::evaluate(const CpgParams& params, bool compensating,
                                       std::vector<TrajectoryRow>* trajectory) {
  RolloutResult r = rollout(params, compensating ? compensator_.get() : nullptr, trajectory != nullptr);
  if (trajectory) *trajectory = std::move(r.trajectory);
  return r.metrics;
}

EpisodeMetrics InprocBackend::evaluateInVerificationWorld(const CpgParams& params, bool compensating, int k) {
  const std::unique_ptr<EpisodeWorld> world = worlds_.verification(k);
  Rollout::Options o;
  o.world = world.get();
  o.start = config_.start.get();
  o.compensator = actingOnMean(compensating ? compensator_.get() : nullptr);
  return rollouts_[0]->run(params, o).metrics;
}

RolloutResult InprocBackend::rollout(const CpgParams& params, Compensator* comp, bool record_trajectory) {
  Rollout::Options o;
  o.start = config_.start.get();
  o.record_trajectory = record_trajectory;
  o.compensator = actingOnMean(comp);
  return rollouts_[0]->run(params, o);
}

}  // namespace asc_fish
