#pragma once
// MpiEvaluator: the CandidateSplit of `mpirun -np N train_asc ...` (OpenMPI or any MPI-3 library).
// Each generation is one MPI_Allgather of fixed-size records, one per candidate: its index and the
// 13 numbers of its EpisodeMetrics as raw doubles (bit-exact), plus each process's stop request.
// Built only when CMake finds MPI (asc_fish_mpi, which defines ASC_FISH_HAVE_MPI); the header
// needs no mpi.h.
//
// A process that dies: MPI (mpirun) ends the whole job and every survivor with it, so the run
// never hangs; the checkpoint written after the last finished phase resumes it when the same
// command is run again. A process that fails with an error aborts the job the same way (abort()).
#include <atomic>
#include <string>
#include <vector>

#include "asc_fish/core/training/candidate_split.h"

namespace asc_fish {

class MpiEvaluator : public CandidateSplit {
 public:
  // True when this process was started by an MPI launcher (mpirun, srun): then MPI is initialised.
  static bool launchedByMpi();
  // MPI_Init; local_stop is this process's own stop request (the signal handler's flag).
  MpiEvaluator(int* argc, char*** argv, const std::atomic<bool>* local_stop);
  ~MpiEvaluator() override;  // MPI_Finalize
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void exchange(std::vector<EpisodeMetrics>& metrics) override;
  const std::atomic<bool>* stopFlag() const override { return &agreed_stop_; }

  // Throws std::runtime_error naming `what` unless every process holds the same value (e.g. the
  // phase a resumed run starts at: the processes must share one results folder).
  void requireAgreement(long value, const std::string& what);
  // Ends the whole job (every process) with this exit code, after printing message on this one.
  [[noreturn]] void abort(const std::string& message, int code);

  // Seconds spent inside exchange() so far (communication and waiting for the slowest process),
  // and how many exchanges (generations) that was.
  double exchangeSeconds() const { return exchange_s_; }
  long exchanges() const { return exchanges_; }
  // The communication alone: mean seconds of one exchange of a generation of `candidates` when no
  // process waits for another (every process calls it; `repetitions` back-to-back exchanges).
  double timeExchange(int candidates, int repetitions);

 private:
  int rank_ = 0;
  int size_ = 1;
  const std::atomic<bool>* local_stop_;
  std::atomic<bool> agreed_stop_{false};
  std::vector<double> send_, recv_;
  double exchange_s_ = 0.0;
  long exchanges_ = 0;
  bool spin_ = false;  // poll without sleeping (timeExchange)
};

}  // namespace asc_fish
