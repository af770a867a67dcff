// The worker pool that runs the frontend's and the backend's parallel loops: every index of
// a loop runs once, on a valid worker, and its writes are visible when the loop returns,
// whether the workers were still spinning from the previous loop or had gone to sleep.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "runtime/thread_pool.hpp"

namespace softgpu::detail {
namespace {

/// Runs one loop of `count` indices and checks that each ran exactly once on a worker of the pool.
void expectEachIndexOnce(ThreadPool& pool, int count) {
  std::vector<int> runs(static_cast<std::size_t>(count), 0);  // plain ints: run() must publish them
  std::atomic<int> badWorker{0};
  pool.parallelFor(count, [&](int index, int worker) {
    if (worker < 0 || worker >= pool.size()) badWorker.fetch_add(1, std::memory_order_relaxed);
    ++runs[static_cast<std::size_t>(index)];
  });
  EXPECT_EQ(badWorker.load(), 0);
  for (int i = 0; i < count; ++i) ASSERT_EQ(runs[static_cast<std::size_t>(i)], 1) << "index " << i << " of " << count;
}

TEST(RuntimeThreadPool, RunsEveryIndexOnceForAnyCountAndPoolSize) {
  for (int threads : {1, 2, 3, 8}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int count : {0, 1, 2, 3, 7, 64, 1000}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, " << count << " indices");
      expectEachIndexOnce(pool, count);
    }
  }
}

TEST(RuntimeThreadPool, BackToBackLoopsWhileTheWorkersStillSpin) {
  // Loops a few microseconds apart, as a frame's stages are: the workers take the next loop
  // from their spin without sleeping in between.
  ThreadPool pool(3);
  for (int loop = 0; loop < 2000; ++loop) expectEachIndexOnce(pool, 1 + loop % 9);
}

TEST(RuntimeThreadPool, WakesWorkersThatWentToSleep) {
  // Gaps longer than the spin put the worker to sleep. Each loop's first task waits until
  // the second has started, which only the woken worker can take: a lost wake-up fails.
  ThreadPool pool(2);
  for (int loop = 0; loop < 20; ++loop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::atomic<int> started{0};
    std::atomic<bool> timedOut{false};
    pool.parallelFor(2, [&](int, int) {
      started.fetch_add(1);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (started.load() < 2) {
        if (std::chrono::steady_clock::now() > deadline) {
          timedOut = true;
          return;
        }
        std::this_thread::yield();
      }
    });
    ASSERT_FALSE(timedOut.load()) << "loop " << loop << ": the sleeping worker never took the second task";
  }
}

TEST(RuntimeThreadPool, DestroysAPoolWhoseWorkersSpinOrSleep) {
  for (int i = 0; i < 50; ++i) {
    ThreadPool pool(4);
    expectEachIndexOnce(pool, 16);
    if (i % 2) std::this_thread::sleep_for(std::chrono::microseconds(300));  // past the spin: asleep
  }  // each destructor must stop its workers, spinning or not, or the test hangs
}

}  // namespace
}  // namespace softgpu::detail
