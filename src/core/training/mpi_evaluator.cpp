#include "asc_fish/core/training/mpi_evaluator.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace asc_fish {

namespace {

// Per candidate: index, then EpisodeMetrics field by field; one more slot for the stop request.
constexpr int kFields = 14;

void pack(const EpisodeMetrics& m, long index, double* out) {
  const double v[kFields] = {static_cast<double>(index), m.score, m.total_reward, m.speed_mps, m.energy_j,
                             m.energy_per_m, m.deviation_pct, m.success ? 1.0 : 0.0, static_cast<double>(m.steps),
                             m.duration_s, m.progress_m, m.distance_m, static_cast<double>(m.waypoints_reached),
                             static_cast<double>(static_cast<int>(m.reason))};
  std::memcpy(out, v, sizeof(v));
}

EpisodeMetrics unpack(const double* v) {
  EpisodeMetrics m;
  m.score = v[1];
  m.total_reward = v[2];
  m.speed_mps = v[3];
  m.energy_j = v[4];
  m.energy_per_m = v[5];
  m.deviation_pct = v[6];
  m.success = v[7] != 0.0;
  m.steps = static_cast<int>(v[8]);
  m.duration_s = v[9];
  m.progress_m = v[10];
  m.distance_m = v[11];
  m.waypoints_reached = static_cast<int>(v[12]);
  m.reason = static_cast<DoneReason>(static_cast<int>(v[13]));
  return m;
}

void check(int rc, const char* call) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

}  // namespace

bool MpiEvaluator::launchedByMpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(var) != nullptr) return true;
  }
  return false;
}

MpiEvaluator::MpiEvaluator(int* argc, char*** argv, const std::atomic<bool>* local_stop) : local_stop_(local_stop) {
  check(MPI_Init(argc, argv), "MPI_Init");
  // Errors come back as codes (and become exceptions), so a failing call is reported by the
  // program rather than by MPI's default handler.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiEvaluator::~MpiEvaluator() { MPI_Finalize(); }

void MpiEvaluator::exchange(std::vector<EpisodeMetrics>& metrics) {
  const auto t0 = std::chrono::steady_clock::now();
  const long n = static_cast<long>(metrics.size());
  // Every process sends the same number of records (ceil(n / size)); a slot past the end of the
  // generation carries index -1. One record more holds the stop request.
  const long per_rank = (n + size_ - 1) / size_ + 1;
  send_.assign(static_cast<std::size_t>(per_rank * kFields), -1.0);
  long k = 0;
  for (long i = 0; i < n; ++i) {
    if (owns(static_cast<int>(i))) pack(metrics[i], i, &send_[static_cast<std::size_t>(k++ * kFields)]);
  }
  send_[static_cast<std::size_t>((per_rank - 1) * kFields)] = (local_stop_ != nullptr && *local_stop_) ? 1.0 : 0.0;
  recv_.resize(static_cast<std::size_t>(per_rank * kFields * size_));
  // Non-blocking, polled with short sleeps: a rank that finished its share first would otherwise
  // spin inside MPI_Allgather on the core its neighbour still needs (OpenMPI busy-waits), which
  // costs a rank that shares its cores (2 ranks on 2 cores, or a busy node) a third of its speed.
  // A generation takes about a second, the sleeps add at most a fifth of a millisecond to it.
  MPI_Request request;
  check(MPI_Iallgather(send_.data(), static_cast<int>(per_rank * kFields), MPI_DOUBLE, recv_.data(),
                       static_cast<int>(per_rank * kFields), MPI_DOUBLE, MPI_COMM_WORLD, &request),
        "MPI_Iallgather");
  for (int done = 0;;) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) break;
    if (!spin_) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  long filled = 0;
  bool stop = false;
  for (int r = 0; r < size_; ++r) {
    const double* block = &recv_[static_cast<std::size_t>(r * per_rank * kFields)];
    for (long j = 0; j + 1 < per_rank; ++j) {
      const double* rec = block + j * kFields;
      if (rec[0] < 0.0) continue;
      const long i = static_cast<long>(rec[0]);
      if (i >= n || i % size_ != r) throw std::runtime_error("MPI: rank " + std::to_string(r) + " sent candidate " + std::to_string(i) + " it does not own");
      metrics[i] = unpack(rec);
      ++filled;
    }
    stop = stop || block[(per_rank - 1) * kFields] != 0.0;
  }
  if (filled != n) {
    throw std::runtime_error("MPI: " + std::to_string(filled) + " of " + std::to_string(n) +
                             " candidates came back; the ranks disagree on the generation");
  }
  if (stop) agreed_stop_ = true;
  exchange_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++exchanges_;
}

double MpiEvaluator::timeExchange(int candidates, int repetitions) {
  std::vector<EpisodeMetrics> metrics(static_cast<std::size_t>(candidates));
  const double before_s = exchange_s_;
  const long before_n = exchanges_;
  check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  spin_ = true;  // the latency itself, not the polling interval
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repetitions; ++r) exchange(metrics);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spin_ = false;
  exchange_s_ = before_s;
  exchanges_ = before_n;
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
