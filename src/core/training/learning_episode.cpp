#include "asc_fish/core/training/learning_episode.h"

#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

void learnFrom(Compensator& learner, const std::vector<CollectedEpisode>& episodes, int updates_per_tick) {
  long ticks = 0;
  for (const CollectedEpisode& e : episodes) {
    for (const CollectedEpisode::Transition& t : e.transitions) {
      learner.observe(t.obs, t.action, t.reward, t.next_obs, t.terminal);
    }
    ticks += e.ticks;
  }
  for (long u = 0; u < ticks * updates_per_tick; ++u) learner.update();
}

void LearningEpisode::attach(Rollout::Options* o) {
  pending_ = false;
  observe_ = CompensatorObserver(comp_.config().observation);
  o->compensator = [this](const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg) {
    obs_ = observe_(s, target, cpg);
    act_ = comp_.act(obs_, false);
    pending_ = true;
    JointVector j;
    for (int i = 0; i < kNumJoints; ++i) j[i] = act_[i];
    return j;
  };
  o->on_tick = [this](const RolloutTick& tick) {
    if (pending_) {
      const bool terminal = tick.task.done && tick.task.reason != DoneReason::kTimeLimit;
      const Eigen::VectorXd next =
          observe_(*tick.observed_after, rollout_.task().currentTarget(), tick.cpg_command);
      const double reward = courseShapedReward(tick.task.reward.reward, next, comp_.config().course_weight);
      if (record_) {
        record_->transitions.push_back({obs_, act_, next, reward, terminal});
      } else {
        comp_.observe(obs_, act_, reward, next, terminal);
      }
      pending_ = false;
    }
    if (record_) ++record_->ticks;
    for (int u = 0; u < updates_per_tick_; ++u) comp_.update();
  };
}

}  // namespace asc_fish
