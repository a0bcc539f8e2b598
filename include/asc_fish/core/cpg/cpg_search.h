#pragma once
// CpgSearch: the optimiser of an ES phase, as batches of CPG parameter vectors to evaluate.
//
// Why not EvolutionStrategy alone: from a random gait (unsynchronised joint frequencies, lags of
// either sign) the mirrored ES with its small sigma climbs to "stop swimming" (score ~0 beats a
// negative one) and never reaches the target (docs/experiments.md, the first grid: 1 of 20 runs). The obstacle is
// the frequency/lag structure, which a local search cannot cross, so the first generations of the
// phase (`scan`) are a deterministic structured scan:
//   stage 1  frequency x lag: all four frequencies set to one value f and the three lags to one
//            value phi (a travelling wave) on a grid, with amplitudes growing to the tail at the
//            initial gait's mean amplitude and no offsets; joint1's phase kept;
//   stage 2  from the best so far: amplitude profile (the initial's own, growing to the tail at
//            three scales) x offsets (the initial's, halved, zero), and joint1's phase (the first
//            strokes set the heading);
//   stage 3  from the best so far: f and phi refined around it, amplitude scale, a common offset
//            (a turning bias).
// Then the paper's mirrored-sampling EvolutionStrategy runs from the best point found, for the
// rest of the phase's generations. With scan_stages = 0 the object is exactly the ES: same
// candidates, same seeds, so the paper's optimiser stays available and bit-identical.
//
// A batch has episodesPerGeneration() points: in a scan stage, that many scan points (the first
// stage starts with the initial point itself); in an ES generation, the ES population in slot order
// and then the mean (when evaluate_mean). Everything is deterministic given the options and the
// fitness values, whatever evaluates the batch (a thread pool in any order, or a graph one by one).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "asc_fish/core/cpg/evolution_strategy.h"

namespace asc_fish {

class CpgSearch {
 public:
  static constexpr int kScanStages = 3;

  // initial: a CPG parameter vector (16, in CpgParams's box). scan_stages in [0, kScanStages].
  CpgSearch(const Eigen::VectorXd& initial, const EvolutionStrategy::Options& es, int scan_stages);
  ~CpgSearch();

  // The points of the current generation (repeated calls return the same batch until tell()).
  const std::vector<Eigen::VectorXd>& ask();
  // One finite fitness per point of ask(), in order.
  void tell(const std::vector<double>& fitness);

  bool scanning() const { return stage_ < scan_stages_; }
  int generation() const { return generation_; }
  const Eigen::VectorXd& best() const { return best_; }
  double bestFitness() const { return best_fitness_; }
  // The point the search stands on: the scan's incumbent, or the ES mean.
  Eigen::VectorXd mean() const;
  // The candidates' (not the mean's) statistics of the last tell().
  double lastPopulationMean() const { return last_mean_; }
  double lastPopulationBest() const { return last_best_; }
  long episodesPerGeneration() const;

  // The `count` points of scan stage `stage` (0-based) from the phase's initial point and the best
  // point so far (the incumbent).
  static std::vector<Eigen::VectorXd> scanPoints(int stage, const Eigen::VectorXd& initial,
                                                 const Eigen::VectorXd& incumbent, int count);

 private:
  EvolutionStrategy::Options options_;
  int scan_stages_;
  int stage_ = 0;
  int generation_ = 0;
  Eigen::VectorXd initial_, best_;
  double best_fitness_;
  double last_mean_ = 0.0, last_best_ = 0.0;
  std::vector<Eigen::VectorXd> batch_;
  bool asked_ = false;
  std::unique_ptr<EvolutionStrategy> es_;
};

}  // namespace asc_fish
