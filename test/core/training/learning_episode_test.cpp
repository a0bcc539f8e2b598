// LearningEpisode: the transitions an in-process compensator stores are the node's. In a world
// with observation noise a transition's next observation is the noisy one the next tick acts on
// (as sac_compensator stores it), not the true state's; without noise it is the true state's.
#include "asc_fish/core/training/learning_episode.h"

#include <gtest/gtest.h>

#include <vector>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/sim/fish_sim.h"

using namespace asc_fish;

namespace {

constexpr int kStateEntries = kCompensatorObsDim - kNumJoints;  // what the observation says of the fish

// Acts zero (so the episode does not depend on what it observes) and records what it is given.
class RecordingCompensator : public Compensator {
 public:
  RecordingCompensator() {
    config_.obs_dim = kCompensatorObsDim;
    config_.act_dim = kNumJoints;
  }
  std::string algorithm() const override { return "recording"; }
  const CompensatorConfig& config() const override { return config_; }
  Eigen::VectorXd act(const Eigen::VectorXd& obs, bool deterministic) override {
    EXPECT_FALSE(deterministic) << "a learning episode explores";
    acted.push_back(obs);
    return Eigen::VectorXd::Zero(kNumJoints);
  }
  void observe(const Eigen::VectorXd& obs, const Eigen::VectorXd&, double, const Eigen::VectorXd& next_obs,
               bool) override {
    stored_obs.push_back(obs);
    stored_next.push_back(next_obs);
  }
  UpdateStats update() override {
    ++updates_;
    return {};
  }
  long bufferSize() const override { return static_cast<long>(stored_obs.size()); }
  std::vector<StoredTransition> storedTransitions() const override { return {}; }
  long updates() const override { return updates_; }
  void save(const std::string&) const override {}
  void load(const std::string&) override {}
  void saveLearner(const std::string&) const override {}
  void loadLearner(const std::string&) override {}

  std::vector<Eigen::VectorXd> acted, stored_obs, stored_next;

 private:
  CompensatorConfig config_;
  long updates_ = 0;
};

struct Episode {
  RecordingCompensator comp;
  RolloutResult result;
};

void learnOnce(const EpisodeWorld& world, Episode* out) {
  TaskSpec task = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  task.time_limit = 1.0;  // 50 ticks, truncated by the time limit
  const FishSim sim(defaultModelPath());
  Rollout rollout(sim, task);
  LearningEpisode learning(out->comp, rollout, 2);
  Rollout::Options o;
  o.world = &world;
  learning.attach(&o);
  out->result = rollout.run(loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml"), o);
}

}  // namespace

TEST(LearningEpisode, ANoisyTransitionStoresTheNoisyNextObservationLikeTheNode) {
  const FishSim sim(defaultModelPath());
  EpisodeWorld quiet = nominalWorld(worldParamsOf(*sim.model()));
  EpisodeWorld noisy = quiet;
  noisy.noise.heading = 0.05;
  noisy.noise.joint_angle = 0.01;
  noisy.noise_seed = 9;
  Episode q, n;
  learnOnce(quiet, &q);
  learnOnce(noisy, &n);
  ASSERT_EQ(n.result.metrics.steps, 50);
  for (const Episode* e : {&q, &n}) {
    ASSERT_EQ(e->comp.stored_obs.size(), 50u);
    ASSERT_EQ(e->comp.acted.size(), 50u);
    EXPECT_EQ(e->comp.updates(), 100) << "updates_per_tick each tick";
    // The transitions chain: each one's next observation of the fish (entries 0..13; 14..17 are
    // the CPG command, of this tick in the next observation) is what the next tick acted on.
    for (std::size_t t = 0; t < 50; ++t) EXPECT_EQ(e->comp.stored_obs[t], e->comp.acted[t]) << "tick " << t;
    for (std::size_t t = 0; t + 1 < 50; ++t) {
      EXPECT_EQ(e->comp.stored_next[t].head(kStateEntries), e->comp.acted[t + 1].head(kStateEntries)) << "tick " << t;
    }
  }
  // Acting zero, both episodes swim the same true states: the quiet next observations are the
  // true ones, and every noisy one differs from them.
  ASSERT_EQ(n.result.metrics.score, q.result.metrics.score);
  for (std::size_t t = 0; t < 50; ++t) {
    EXPECT_NE(n.comp.stored_next[t].head(kStateEntries), q.comp.stored_next[t].head(kStateEntries))
        << "tick " << t << " stored the true next state";
    EXPECT_EQ(n.comp.stored_next[t].tail(kNumJoints), q.comp.stored_next[t].tail(kNumJoints)) << "tick " << t;
  }
}
