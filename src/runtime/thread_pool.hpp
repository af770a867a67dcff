// A fixed set of worker threads that run parallel loops. The calling thread takes part as
// worker 0, so a pool of one thread runs everything inline (the synchronous mode).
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
  void run(int count, Task task, void* context);
  void workerLoop(int worker);
  void drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint64_t generation_ = 0;
  bool stopping_ = false;
  Task task_ = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  int busy_ = 0;
};

}  // namespace softgpu::detail
