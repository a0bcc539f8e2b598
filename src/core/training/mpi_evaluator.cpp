#include "asc_fish/core/training/mpi_evaluator.h"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace asc_fish {

namespace {

// Per candidate: index + 1 (0: no rank evaluated it), then EpisodeMetrics field by field, each as
// the 64 bits of a double. Per rank after the candidates: its claims that gave it a candidate,
// those that came back empty, and its stop request.
constexpr int kFields = 14;
constexpr int kRankFields = 3;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

double value(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof(v));
  return v;
}

void pack(const EpisodeMetrics& m, long index, std::uint64_t* out) {
  const double v[kFields - 1] = {m.score, m.total_reward, m.speed_mps, m.energy_j, m.energy_per_m,
                                 m.deviation_pct, m.success ? 1.0 : 0.0, static_cast<double>(m.steps),
                                 m.duration_s, m.progress_m, m.distance_m, static_cast<double>(m.waypoints_reached),
                                 static_cast<double>(static_cast<int>(m.reason))};
  out[0] = static_cast<std::uint64_t>(index + 1);
  for (int f = 1; f < kFields; ++f) out[f] = bits(v[f - 1]);
}

EpisodeMetrics unpack(const std::uint64_t* r) {
  EpisodeMetrics m;
  m.score = value(r[1]);
  m.total_reward = value(r[2]);
  m.speed_mps = value(r[3]);
  m.energy_j = value(r[4]);
  m.energy_per_m = value(r[5]);
  m.deviation_pct = value(r[6]);
  m.success = value(r[7]) != 0.0;
  m.steps = static_cast<int>(value(r[8]));
  m.duration_s = value(r[9]);
  m.progress_m = value(r[10]);
  m.distance_m = value(r[11]);
  m.waypoints_reached = static_cast<int>(value(r[12]));
  m.reason = static_cast<DoneReason>(static_cast<int>(value(r[13])));
  return m;
}

void check(int rc, const char* call) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct MpiEvaluator::Window {
  MPI_Win win = MPI_WIN_NULL;
  long* counter = nullptr;  // rank 0's: how many claims were made in the run, over all ranks
};

bool MpiEvaluator::launchedByMpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(var) != nullptr) return true;
  }
  return false;
}

MpiEvaluator::MpiEvaluator(int* argc, char*** argv, const std::atomic<bool>* local_stop)
    : main_thread_(std::this_thread::get_id()), local_stop_(local_stop), window_(std::make_unique<Window>()) {
  // A process's threads claim candidates, one at a time (claim_mutex_).
  int provided = MPI_THREAD_SINGLE;
  check(MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  threads_may_claim_ = provided >= MPI_THREAD_SERIALIZED;
  // Errors come back as codes (and become exceptions), so a failing call is reported by the
  // program rather than by MPI's default handler.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  // The counter lives on rank 0; every rank (rank 0 too) reaches it by MPI_Fetch_and_op inside one
  // passive-target epoch that lasts the whole run. When every rank is on one node the window is
  // shared memory (OpenMPI's osc/sm: a claim is an atomic operation in place, 9-13 us here, where
  // its general window took 20-1800 us under load).
  MPI_Comm node = MPI_COMM_NULL;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node), "MPI_Comm_split_type");
  int node_size = 0;
  MPI_Comm_size(node, &node_size);
  MPI_Comm_free(&node);
  const MPI_Aint bytes = rank_ == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0;
  if (node_size == size_) {
    check(MPI_Win_allocate_shared(bytes, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &window_->counter,
                                  &window_->win),
          "MPI_Win_allocate_shared");
  } else {
    check(MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &window_->counter, &window_->win),
          "MPI_Win_allocate");
  }
  MPI_Win_set_errhandler(window_->win, MPI_ERRORS_RETURN);
  check(MPI_Win_lock_all(MPI_MODE_NOCHECK, window_->win), "MPI_Win_lock_all");
  if (rank_ == 0) {
    *window_->counter = 0;
    check(MPI_Win_sync(window_->win), "MPI_Win_sync");
  }
  check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");  // no claim before the counter is set
}

MpiEvaluator::~MpiEvaluator() {
  if (window_->win != MPI_WIN_NULL) {
    MPI_Win_unlock_all(window_->win);
    MPI_Win_free(&window_->win);
  }
  MPI_Finalize();
}

void MpiEvaluator::beginGeneration(int n) {
  n_ = n;
  claimed_.clear();
  missed_ = 0;
  exhausted_ = false;
}

int MpiEvaluator::claim() {
  if (!threads_may_claim_ && std::this_thread::get_id() != main_thread_) {
    throw std::runtime_error("MPI: this MPI library does not allow calls from several threads "
                             "(no MPI_THREAD_SERIALIZED); run with --threads 1");
  }
  const std::lock_guard<std::mutex> lock(claim_mutex_);
  // Once one of this process's claims came back empty, its other threads need not ask again.
  if (exhausted_) return -1;
  const auto t0 = std::chrono::steady_clock::now();
  const long one = 1;
  long taken = 0;
  check(MPI_Fetch_and_op(&one, &taken, MPI_LONG, 0, 0, MPI_SUM, window_->win), "MPI_Fetch_and_op");
  check(MPI_Win_flush(0, window_->win), "MPI_Win_flush");
  claim_s_ += secondsSince(t0);
  ++claims_;
  const long i = taken - base_;
  if (i < 0) throw std::runtime_error("MPI: the claim counter is behind this rank's generation");
  if (i >= n_) {
    exhausted_ = true;
    ++missed_;
    return -1;
  }
  claimed_.push_back(static_cast<int>(i));
  return static_cast<int>(i);
}

void MpiEvaluator::exchange(std::vector<EpisodeMetrics>& metrics) {
  const auto t0 = std::chrono::steady_clock::now();
  const long n = static_cast<long>(metrics.size());
  if (n != n_) throw std::runtime_error("MPI: exchange of a generation that was not begun");
  // Every rank fills only its own records and its own slot; OR over the ranks assembles the whole
  // generation without changing a bit of any value.
  const std::size_t words = static_cast<std::size_t>(n * kFields + size_ * kRankFields);
  send_.assign(words, 0U);
  for (int i : claimed_) pack(metrics[i], i, &send_[static_cast<std::size_t>(i) * kFields]);
  std::uint64_t* mine = &send_[static_cast<std::size_t>(n * kFields + rank_ * kRankFields)];
  mine[0] = static_cast<std::uint64_t>(claimed_.size());
  mine[1] = static_cast<std::uint64_t>(missed_);
  mine[2] = (local_stop_ != nullptr && *local_stop_) ? 1U : 0U;
  recv_.resize(words);
  // Non-blocking, polled with short sleeps: a rank that finished first would otherwise spin inside
  // MPI_Allreduce on the core its neighbour still needs (OpenMPI busy-waits), which costs a rank
  // that shares its cores (2 ranks on 2 cores, or a busy node) a third of its speed. With the
  // candidates claimed one at a time the wait is at most one episode; the sleeps add at most a
  // fifth of a millisecond to a generation of about a second.
  MPI_Request request;
  check(MPI_Iallreduce(send_.data(), recv_.data(), static_cast<int>(words), MPI_UINT64_T, MPI_BOR,
                       MPI_COMM_WORLD, &request),
        "MPI_Iallreduce");
  for (int done = 0;;) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) break;
    if (!spin_) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  // The claims of all ranks: each rank's counts sit in its own slot, so the OR kept them apart.
  long taken = 0, missed = 0;
  bool stop = false;
  for (int r = 0; r < size_; ++r) {
    const std::uint64_t* slot = &recv_[static_cast<std::size_t>(n * kFields + r * kRankFields)];
    taken += static_cast<long>(slot[0]);
    missed += static_cast<long>(slot[1]);
    stop = stop || slot[2] != 0U;
  }
  long filled = 0;
  for (long i = 0; i < n; ++i) {
    const std::uint64_t* rec = &recv_[static_cast<std::size_t>(i * kFields)];
    if (rec[0] != static_cast<std::uint64_t>(i + 1)) continue;
    metrics[i] = unpack(rec);
    ++filled;
  }
  // Every candidate present from n claims in all: each was evaluated by exactly one rank.
  if (filled != n || taken != n) {
    throw std::runtime_error("MPI: " + std::to_string(filled) + " of " + std::to_string(n) +
                             " candidates came back from " + std::to_string(taken) +
                             " claims; the ranks disagree on the generation");
  }
  // The counter now stands at base_ + every claim of the generation, the empty ones included.
  base_ += taken + missed;
  if (stop) agreed_stop_ = true;
  claimed_in_run_ += static_cast<long>(claimed_.size());
  exchange_s_ += secondsSince(t0);
  ++exchanges_;
}

double MpiEvaluator::timeGeneration(int candidates, int repetitions) {
  std::vector<EpisodeMetrics> metrics(static_cast<std::size_t>(candidates));
  const double before_x = exchange_s_, before_c = claim_s_;
  const long before_n = exchanges_, before_k = claims_, before_in_run = claimed_in_run_;
  check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  spin_ = true;  // the latency itself, not the polling interval
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repetitions; ++r) {
    beginGeneration(candidates);
    while (claim() >= 0) {
    }
    exchange(metrics);
  }
  const double s = secondsSince(t0);
  spin_ = false;
  exchange_s_ = before_x;
  claim_s_ = before_c;
  exchanges_ = before_n;
  claims_ = before_k;
  claimed_in_run_ = before_in_run;
  return s / repetitions;
}

void MpiEvaluator::requireAgreement(long value, const std::string& what) {
  long lo = value, hi = value;
  check(MPI_Allreduce(&value, &lo, 1, MPI_LONG, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  check(MPI_Allreduce(&value, &hi, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  if (lo != hi) {
    throw std::runtime_error("MPI ranks disagree on " + what + " (" + std::to_string(lo) + " to " +
                             std::to_string(hi) + "); every rank must see the same results folder");
  }
}

void MpiEvaluator::abort(const std::string& message, int code) {
  std::cerr << message << std::endl;
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace asc_fish
