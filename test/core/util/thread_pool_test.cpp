#include "asc_fish/core/util/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <vector>

namespace asc_fish {
namespace {

TEST(ThreadPool, RunsEveryIndexExactlyOnceOnValidWorkers) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int round = 0; round < 50; ++round) {  // many jobs back to back: no lost wake-ups
      const int n = 1 + round % 13;
      std::vector<std::atomic<int>> hits(n);
      std::atomic<bool> badWorker{false};
      pool.parallelFor(n, [&](int i, int w) {
        hits[i]++;
        if (w < 0 || w >= threads) badWorker = true;
      });
      for (int i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << "threads " << threads << " index " << i;
      EXPECT_FALSE(badWorker);
    }
  }
}

TEST(ThreadPool, UsesSeveralThreadsWhenWorkIsSlow) {
  ThreadPool pool(2);
  std::atomic<int> inside{0}, maxInside{0};
  pool.parallelFor(8, [&](int, int) {
    const int now = ++inside;
    int m = maxInside;
    while (now > m && !maxInside.compare_exchange_weak(m, now)) {}
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    --inside;
  });
  EXPECT_EQ(maxInside, 2);
}

TEST(ThreadPool, RethrowsTheExceptionOfTheLowestIndexAfterRunningAll) {
  ThreadPool pool(3);
  std::atomic<int> ran{0};
  try {
    pool.parallelFor(20, [&](int i, int) {
      ++ran;
      if (i == 7 || i == 15) throw std::runtime_error("index " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 7");
  }
  EXPECT_EQ(ran, 20);
  int after = 0;
  pool.parallelFor(5, [&](int, int) {});  // still usable
  pool.parallelFor(1, [&](int, int) { ++after; });
  EXPECT_EQ(after, 1);
}

TEST(ThreadPool, RefusesZeroThreads) { EXPECT_THROW(ThreadPool(0), std::invalid_argument); }

}  // namespace
}  // namespace asc_fish
