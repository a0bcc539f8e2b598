#pragma once
// ThreadPool: a fixed set of worker threads for data-parallel loops (ES fitness evaluations).
// The calling thread takes part as worker 0, so ThreadPool(1) runs everything inline.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace asc_fish {

class ThreadPool {
 public:
  // num_threads >= 1 (std::invalid_argument otherwise).
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(index, worker) once for every index in [0, n), worker in [0, size()) identifying the
  // thread (so each can own its resources), and returns when all are done. Which worker runs which
  // index is unspecified; results must go to slots chosen by index. If calls throw, all indices still
  // run and the exception of the lowest index is rethrown. Not reentrant.
  void parallelFor(int n, const std::function<void(int index, int worker)>& fn);

 private:
  void workerLoop(int worker);
  void drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int job_size_ = 0;
  int next_index_ = 0;
  int running_ = 0;  // workers inside the current job
  std::uint64_t job_id_ = 0;
  bool stop_ = false;
  int error_index_ = -1;
  std::exception_ptr error_;
};

}  // namespace asc_fish
