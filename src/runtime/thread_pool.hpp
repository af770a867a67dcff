// A fixed set of worker threads that run parallel loops. The calling thread takes part as
// worker 0, so a pool of one thread runs everything inline (the synchronous mode).
//
// Between loops a thread spins for a short while before it sleeps: a frame runs several
// loops a few microseconds apart (the frontend's stages, then the tiles), and waking a
// sleeping thread takes 25-90 us in our VM, as long as a small draw's whole stage.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace softgpu::detail {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs body(index, worker) for index in [0, count), spread over the workers; returns when
  /// all are done. Indices are taken in increasing order from a shared counter.
  template <class Body> void parallelFor(int count, Body&& body) {
    run(count, [](void* ctx, int index, int worker) { (*static_cast<Body*>(ctx))(index, worker); }, &body);
  }

 private:
  using Task = void (*)(void* context, int index, int worker);
  struct Job {
    Task task = nullptr;
    void* context = nullptr;
    int count = 0;
  };
  void run(int count, Task task, void* context);
  void workerLoop(int worker);
  /// Runs tasks of the job until its generation has none left to take.
  void drain(const Job& job, std::uint32_t generation, int worker);
  /// Waits for all tasks of the current run to finish (run's calling thread).
  void awaitRemaining();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  // Guarded by mutex_: the current job and the stop flag.
  Job job_;
  bool stopping_ = false;
  /// One per run, and one more when stopping; written under mutex_, and atomic so that a
  /// spinning worker can watch it without the lock.
  std::atomic<std::uint32_t> generation_{0};
  /// (generation << 32) | the next task index. A worker that wakes after its generation's
  /// tasks are all taken finds another generation or no index left, and takes nothing.
  std::atomic<std::uint64_t> next_{0};
  /// Tasks of the current run not finished yet: run() returns when none is left, without
  /// waiting for workers that never woke in time to take one (waking a sleeping vCPU takes
  /// 25-90 us in our VM, longer than many loops).
  std::atomic<int> remaining_{0};
};

}  // namespace softgpu::detail
