#pragma once
// CandidateSplit: how AscTrainer shares one ES generation's candidates between processes. Every
// process steps the same deterministic schedule (the ES draws each perturbation from (seed,
// generation, index), the compensator phases are seeded), so a candidate is named by its index
// alone: a process evaluates the candidates it owns, and exchange() gives every process every
// candidate's episode metrics. Only those numbers travel, never parameters or policies. Process 0
// owns the outputs (checkpoints, results, progress); the others write nothing.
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
  // Round robin: mirrored pairs (+eps, -eps) cost about the same, so neighbours go to different
  // processes and every process gets an equal share to within one candidate.
  bool owns(int index) const { return index % size() == rank(); }
  // metrics[i] holds the owned candidates' metrics on entry and every candidate's on return, the
  // same on every process. Also the point where a stop request is agreed (stopFlag()).
  virtual void exchange(std::vector<EpisodeMetrics>& metrics) = 0;
  // The stop flag to run the trainer with: set on every process at the same exchange once any
  // process asked to stop, so that none waits for one that has stopped.
  virtual const std::atomic<bool>* stopFlag() const = 0;
};

}  // namespace asc_fish
