#pragma once
// CandidateSplit: how AscTrainer shares one ES generation's candidates between processes. Every
// process steps the same deterministic schedule (the ES draws each perturbation from (seed,
// generation, index), the compensator phases are seeded), so a candidate is named by its index
// alone: each process claims candidates one at a time while any is left and evaluates each as it
// takes it (a process that is slower, or whose core is busy with other work, takes fewer), and
// exchange() gives every process every candidate's episode metrics. Only indices and those numbers
// travel, never parameters or policies. Process 0 owns the outputs (checkpoints, results,
// progress); the others write nothing.
//
// The MPI implementation is core/training/mpi_evaluator.h (built only when MPI is found); without a
// split the trainer is one process, exactly as before.
#include <atomic>
#include <vector>

#include "asc_fish/core/episode/episode_metrics.h"

namespace asc_fish {

class CandidateSplit {
 public:
  virtual ~CandidateSplit() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Starts a generation of n candidates (every process, before any claim of it).
  virtual void beginGeneration(int n) = 0;
  // The next unclaimed candidate of the generation, now this process's to evaluate, or -1 once
  // every candidate is taken. Each candidate goes to exactly one process; which one depends on
  // timing, the results do not. Safe to call from several threads of a process at once.
  virtual int claim() = 0;
  // metrics[i] holds the metrics of the candidates this process claimed on entry and every
  // candidate's on return, the same on every process. Also the point where a stop request is
  // agreed (stopFlag()).
  virtual void exchange(std::vector<EpisodeMetrics>& metrics) = 0;
  // The stop flag to run the trainer with: set on every process at the same exchange once any
  // process asked to stop, so that none waits for one that has stopped.
  virtual const std::atomic<bool>* stopFlag() const = 0;
};

}  // namespace asc_fish
