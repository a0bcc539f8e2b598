#pragma once
// StampPairer: a tick's odometry, joint states (and energy) come on separate connections, so in any
// order, and a connection may lag the others by a tick or more. This pairs them by stamp and hands
// complete ticks on in stamp order. The oldest tick waits for its missing messages while they may
// still come: each connection delivers in order, so a message missing from a topic that has already
// sent a later stamp never will, and the tick is skipped. A topic that stopped altogether fills the
// window; then the oldest tick is skipped too. ROS-free (stamps in ns), so the trainer node's
// pairing is tested without a graph.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace asc_fish {

template <class Odom, class Joints>
class StampPairer {
 public:
  struct Tick {
    std::int64_t stamp = 0;
    Odom odom;
    Joints joints;
    double energy = 0.0;  // 0 without need_energy
  };
  // A tick that will never be complete, with what had arrived of it.
  struct Skipped {
    std::int64_t stamp = 0;
    bool odom = false, joints = false, energy = false;
  };

  // need_energy: a tick also waits for its energy. window: how many incomplete ticks may wait; a
  // connection that lags (a loaded machine) must not lose ticks, so it is wide.
  StampPairer(bool need_energy, std::size_t window) : need_energy_(need_energy), window_(window) {}

  void addOdom(std::int64_t stamp, Odom m) {
    pending_[stamp].odom = std::move(m);
    last_odom_ = std::max(last_odom_, stamp);
  }
  void addJoints(std::int64_t stamp, Joints m) {
    pending_[stamp].joints = std::move(m);
    last_joints_ = std::max(last_joints_, stamp);
  }
  void addEnergy(std::int64_t stamp, double energy) {
    pending_[stamp].energy = energy;
    last_energy_ = std::max(last_energy_, stamp);
  }

  // Appends the ticks complete now, and those that never will be, both in stamp order.
  void take(std::vector<Tick>* ready, std::vector<Skipped>* skipped) {
    while (!pending_.empty()) {
      const auto it = pending_.begin();
      const std::int64_t stamp = it->first;
      Pending& p = it->second;
      if (p.odom && p.joints && (p.energy || !need_energy_)) {
        ready->push_back(Tick{stamp, std::move(*p.odom), std::move(*p.joints), p.energy.value_or(0.0)});
        pending_.erase(it);
        continue;
      }
      const bool no_odom = !p.odom && last_odom_ > stamp;
      const bool no_joints = !p.joints && last_joints_ > stamp;
      const bool no_energy = need_energy_ && !p.energy && last_energy_ > stamp;
      if (!no_odom && !no_joints && !no_energy && pending_.size() <= window_) break;
      skipped->push_back(Skipped{stamp, p.odom.has_value(), p.joints.has_value(), p.energy.has_value()});
      pending_.erase(it);
    }
  }

  // Drops the waiting ticks (a new episode); the newest stamps seen are kept.
  void clear() { pending_.clear(); }
  std::size_t waiting() const { return pending_.size(); }

 private:
  struct Pending {
    std::optional<Odom> odom;
    std::optional<Joints> joints;
    std::optional<double> energy;
  };
  bool need_energy_;
  std::size_t window_;
  std::map<std::int64_t, Pending> pending_;  // by stamp
  std::int64_t last_odom_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_joints_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_energy_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace asc_fish
