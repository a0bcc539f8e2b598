#include "asc_fish/core/episode/swim_back_rollout.h"

#include <memory>
#include <stdexcept>

#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/servo/servo_mux.h"

namespace asc_fish {
SwimBackLeg runSwimBack(FishSim& sim, const RolloutStart& from, SwimBack& controller, double max_time_s, bool record_trajectory,
                        const std::optional<SwimBackTracking>& tracking) {
  if (!from.sim || !from.mux) throw std::invalid_argument("runSwimBack: the start state is incomplete");
  std::optional<TrackedView> view;
  if (tracking) view.emplace(EpisodeTracking{tracking->emulator, tracking->tracker});
  sim.restore(*from.sim);
  ServoMux mux = *from.mux;
  HopfCpg cpg;
  cpg.setState(from.cpg);
  controller.begin(0.0);
  SwimBackLeg leg;
  const double dt = sim.controlPeriod();
  double t = from.mux_time;
  const int max_steps = static_cast<int>(max_time_s / dt) + 1;
  FishState s = sim.observe();  // the truth
  bool have_params = false;
  SwimBackCommand c;
  for (int k = 0; k < max_steps; ++k) {
    bool update = true;
    bool held = false;
    if (tracking) {
      view->see(s);
      update = view->fresh();
      // As the trainer does: no fresh estimate, the fish is held until the tracker has it again.
      const std::optional<FishState>& seen = view->newest();
      held = !seen || !view->valid() || s.time - seen->time > tracking->hold_after;
      if (held) {
        update = false;
        leg.held_s += dt;
      }
    }
    if (update) {
      c = controller.update(tracking ? *view->newest() : s);
      if (!c.note.empty()) leg.notes.push_back(c.note);
      if (c.mode == SwimBackMode::kReady || c.mode == SwimBackMode::kOperator) {
        leg.outcome = c.mode;
        break;
      }
      if (c.changed || !have_params) {
        cpg.setParams(c.params);
        have_params = true;
      }
    }
    mux.setEstop(held || !have_params || c.mode == SwimBackMode::kGlide);
    cpg.step(dt);
    t += dt;
    if (mux.submitCpg(cpg.output(), t)) throw std::logic_error("runSwimBack: the mux refused the CPG");
    const MuxOutput out = mux.update(t);
    if (record_trajectory) leg.trajectory.push_back({s, out.position});
    const StepStatus status = sim.step(out.position);
    if (!status.ok) throw std::runtime_error("runSwimBack: the simulation diverged: " + status.message);
    s = sim.observe();
  }
  leg.time_s = s.time;
  leg.energy_j = sim.energy();
  leg.attempts = controller.attempts();
  if (leg.outcome == SwimBackMode::kReady) {
    mux.setEstop(false);
    leg.next.sim = sim.snapshot();
    leg.next.pose = s.pose;
    leg.next.cpg = cpg.state();
    leg.next.mux = std::make_shared<const ServoMux>(mux);
    leg.next.mux_time = t;
  }
  return leg;
}

}  // namespace asc_fish
