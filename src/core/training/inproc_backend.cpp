#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/training/inproc_backend.h"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/sim/episode_world.h"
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

// The exploration stream of collector episode `episode`: a stream of episode_world's seed chain
// beside the world draw (1) and the observation noise (2), so the same whichever thread or process
// runs it.
constexpr std::uint64_t kCollectorStream = 3;
// The tracker's draws of training episode `episode` (TrainConfig::tracker): the seed chain's next stream.
constexpr std::uint64_t kTrackerStream = 4;

// With TrainConfig::tracker, what the episodes from `episode` on see through (an ES generation shares one).
std::optional<EpisodeTracking> trackingFor(const TrainConfig& config, long episode) {
  if (!config.tracker) return std::nullopt;
  EpisodeTracking t;
  t.emulator.seed = episodeSeed(config.seed, static_cast<std::uint64_t>(episode), kTrackerStream);
  return t;
}

}  // namespace

InprocBackend::InprocBackend(const FishSim& sim, const TaskSpec& task, const TrainConfig& config)
    : config_(config), model_hash_(compiledModelHash(sim.model())) {
  config_.compensator = learnerConfig(config_);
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

std::string InprocBackend::scratchPath(const std::string& what) const {
  // Per process (pid, and the rank: ranks on different hosts may share a pid and a temp folder).
  const std::string rank = split_ ? "_rank" + std::to_string(split_->rank()) : std::string();
  return (fs::temp_directory_path() / ("asc_fish_" + what + "_" + std::to_string(getpid()) + rank + "_" +
                                       std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".bin"))
      .string();
}

void InprocBackend::refreshWorkerCopies() {
  if (!workers_stale_) return;
  const fs::path tmp = scratchPath("workers");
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
  const std::optional<EpisodeTracking> tracking = trackingFor(config_, first_episode);
  auto run = [&](int i, int worker) {
    Rollout::Options ro;
    ro.world = world.get();
    ro.start = config_.start.get();
    if (tracking) ro.tracking = &*tracking;
    if (compensating) ro.compensator = actingOnMean(worker_compensators_[worker].get());
    out[i] = rollouts_[worker]->run(candidates[i], ro).metrics;
  };
  ThreadPool pool(config_.threads);
  if (!split_) {
    pool.parallelFor(static_cast<int>(candidates.size()), run);
    return out;
  }
  // Each thread of each process takes the next unclaimed candidate as it frees up, so a process
  // whose core is slower or busier takes fewer. Every process, stopping or not, takes part in every
  // exchange: the split agrees the stop there.
  split_->beginGeneration(static_cast<int>(candidates.size()));
  pool.parallelFor(config_.threads, [&](int, int worker) {
    for (int i = split_->claim(); i >= 0; i = split_->claim()) run(i, worker);
  });
  split_->exchange(out);
  return out;
}

EpisodeMetrics InprocBackend::runCompensatorEpisode(const CpgParams& params, bool learn, long episode) {
  const std::unique_ptr<EpisodeWorld> world = worlds_.compensatorEpisode(episode);
  const std::optional<EpisodeTracking> tracking = trackingFor(config_, episode);
  Rollout& rollout = *rollouts_[0];
  Rollout::Options ro;
  ro.world = world.get();
  ro.start = config_.start.get();
  if (tracking) ro.tracking = &*tracking;
  if (!learn) {
    ro.compensator = actingOnMean(compensator_.get());
    return rollout.run(params, ro).metrics;
  }
  LearningEpisode learning(*compensator_, rollout, config_.updates_per_tick);
  learning.attach(&ro);
  workers_stale_ = true;
  return rollout.run(params, ro).metrics;
}

std::vector<EpisodeMetrics> InprocBackend::collectCompensatorEpisodes(const CpgParams& params, long first_episode,
                                                                      int count) {
  const std::string snapshot = scratchPath("collectors");
  compensator_->save(snapshot);
  struct RemoveAtExit {  // also when an episode throws
    const std::string& path;
    ~RemoveAtExit() {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  } remove_snapshot{snapshot};
  // A collector acts only: no replay buffer to speak of. Its warm-up (uniform actions) lasts as long
  // as the learner's would have had left at the snapshot.
  CompensatorConfig acting = config_.compensator;
  acting.buffer_capacity = 1;
  acting.random_steps = std::max(0L, acting.random_steps - compensator_->bufferSize());
  std::vector<EpisodeMetrics> out(count);
  std::vector<CollectedEpisode> collected(count);
  ThreadPool pool(config_.threads);
  pool.parallelFor(count, [&](int j, int worker) {
    const long episode = first_episode + j;
    CompensatorConfig own = acting;
    own.seed = episodeSeed(config_.compensator.seed, static_cast<std::uint64_t>(episode), kCollectorStream);
    const std::unique_ptr<Compensator> collector = makeCompensator(own);
    collector->load(snapshot);
    const std::unique_ptr<EpisodeWorld> world = worlds_.compensatorEpisode(episode);
    const std::optional<EpisodeTracking> tracking = trackingFor(config_, episode);
    Rollout& rollout = *rollouts_[worker];
    Rollout::Options ro;
    ro.world = world.get();
    ro.start = config_.start.get();
    if (tracking) ro.tracking = &*tracking;
    LearningEpisode learning(*collector, rollout, &collected[j]);
    learning.attach(&ro);
    out[j] = rollout.run(params, ro).metrics;
  });
  learnFrom(*compensator_, collected, config_.updates_per_tick);
  workers_stale_ = true;
  return out;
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
