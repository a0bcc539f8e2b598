#include "asc_fish/core/util/thread_pool.h"

#include <stdexcept>
#include <string>

namespace asc_fish {

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads < 1) {
    throw std::invalid_argument("ThreadPool: num_threads = " + std::to_string(num_threads) +
                                " must be >= 1");
  }
  for (int w = 1; w < num_threads; ++w) workers_.emplace_back([this, w] { workerLoop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::drain(int worker) {
  // Called with the lock not held; takes indices one at a time (episodes are long, so the lock is
  // cheap next to the work, and dynamic assignment balances uneven episode lengths).
  for (;;) {
    int index;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (next_index_ >= job_size_) return;
      index = next_index_++;
    }
    try {
      (*job_)(index, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_index_ < 0 || index < error_index_) {
        error_index_ = index;
        error_ = std::current_exception();
      }
    }
  }
}

void ThreadPool::workerLoop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || job_id_ != seen; });
      if (stop_) return;
      seen = job_id_;
      ++running_;
    }
    drain(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    done_.notify_all();
  }
}

void ThreadPool::parallelFor(int n, const std::function<void(int index, int worker)>& fn) {
  if (n <= 0) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_size_ = n;
    next_index_ = 0;
    error_index_ = -1;
    error_ = nullptr;
    ++job_id_;
  }
  wake_.notify_all();
  drain(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return running_ == 0 && next_index_ >= job_size_; });
    job_ = nullptr;
    job_size_ = 0;
    error = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace asc_fish
