#pragma once
// MpiEvaluator: the CandidateSplit of `mpirun -np N train_asc ...` (OpenMPI or any MPI-3 library).
// The candidates of a generation are handed out by one shared counter in an MPI window on rank 0:
// a claim is one MPI_Fetch_and_op (no rank is a master that only hands out work; rank 0 evaluates
// candidates like every other). Each generation ends with one MPI_Allreduce (bitwise OR) of one
// record per candidate, filled by the rank that evaluated it: its index and the 13 numbers of its
// EpisodeMetrics as raw bits (bit-exact), plus each rank's claim count and stop request.
// Built only when CMake finds MPI (asc_fish_mpi, which defines ASC_FISH_HAVE_MPI); the header
// needs no mpi.h.
//
// A process that dies: MPI (mpirun) ends the whole job and every survivor with it, so the run
// never hangs; the checkpoint written after the last finished phase resumes it when the same
// command is run again. A process that fails with an error aborts the job the same way (abort()).
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "asc_fish/core/training/candidate_split.h"

namespace asc_fish {

class MpiEvaluator : public CandidateSplit {
 public:
  // True when this process was started by an MPI launcher (mpirun, srun): then MPI is initialised.
  static bool launchedByMpi();
  // MPI_Init_thread and the claim counter's window (collective); local_stop is this process's own
  // stop request (the signal handler's flag).
  MpiEvaluator(int* argc, char*** argv, const std::atomic<bool>* local_stop);
  ~MpiEvaluator() override;  // the window, then MPI_Finalize
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void beginGeneration(int n) override;
  // Thread-safe: this process's claims are serialised (MPI_THREAD_SERIALIZED suffices).
  int claim() override;
  void exchange(std::vector<EpisodeMetrics>& metrics) override;
  const std::atomic<bool>* stopFlag() const override { return &agreed_stop_; }

  // Throws std::runtime_error naming `what` unless every process holds the same value (e.g. the
  // phase a resumed run starts at: the processes must share one results folder).
  void requireAgreement(long value, const std::string& what);
  // Ends the whole job (every process) with this exit code, after printing message on this one.
  [[noreturn]] void abort(const std::string& message, int code);

  // Seconds spent inside exchange() so far (communication and waiting for the slowest process),
  // how many exchanges (generations) that was, and the seconds and number of claims.
  double exchangeSeconds() const { return exchange_s_; }
  long exchanges() const { return exchanges_; }
  double claimSeconds() const { return claim_s_; }
  long claims() const { return claims_; }
  // The candidates this process evaluated in the run so far (the exchanges' share of the work).
  long claimedInRun() const { return claimed_in_run_; }
  // The communication alone: mean seconds of one generation of `candidates` without episodes
  // (the claims and the exchange; every process calls it; `repetitions` back-to-back generations).
  double timeGeneration(int candidates, int repetitions);

 private:
  struct Window;  // the MPI window of the claim counter (mpi.h stays out of this header)
  int rank_ = 0;
  int size_ = 1;
  bool threads_may_claim_ = false;  // the MPI library is safe for serialised calls from any thread
  std::thread::id main_thread_;
  const std::atomic<bool>* local_stop_;
  std::atomic<bool> agreed_stop_{false};
  std::unique_ptr<Window> window_;
  std::mutex claim_mutex_;
  // This generation: its size, the counter's value when it began (the same on every process),
  // the candidates this process claimed, and its claims that came back empty (exactly one, unless
  // an episode failed).
  int n_ = 0;
  long base_ = 0;
  std::vector<int> claimed_;
  long missed_ = 0;
  bool exhausted_ = false;
  std::vector<std::uint64_t> send_, recv_;
  double exchange_s_ = 0.0, claim_s_ = 0.0;
  long exchanges_ = 0, claims_ = 0, claimed_in_run_ = 0;
  bool spin_ = false;  // poll without sleeping (timeGeneration)
};

}  // namespace asc_fish
