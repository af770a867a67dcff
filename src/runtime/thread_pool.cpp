// Worker threads for parallel loops (see thread_pool.hpp).
#include "thread_pool.hpp"

#include <chrono>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace softgpu::detail {

namespace {

/// How long a thread spins before it sleeps: longer than the serial gaps between a frame's
/// loops, short enough that an idle pool gives its cores back at once.
constexpr std::chrono::microseconds kSpin{100};

/// Tells the core that this thread is spinning (it yields the core's resources to the
/// other hardware thread and saves power).
inline void spinPause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

/// Spins until done() or kSpin has passed; whether done() became true.
template <class Done> bool spinUntil(Done&& done) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  while (true) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
      spinPause();
    }
    if (std::chrono::steady_clock::now() >= deadline) return done();
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { workerLoop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    generation_.fetch_add(1, std::memory_order_release);  // ends the workers' spin
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::drain(const Job& job, std::uint32_t generation, int worker) {
  std::uint64_t claim = next_.load(std::memory_order_relaxed);
  while ((claim >> 32) == generation && static_cast<int>(claim & 0xFFFFFFFFu) < job.count) {
    if (!next_.compare_exchange_weak(claim, claim + 1, std::memory_order_relaxed)) continue;
    job.task(job.context, static_cast<int>(claim & 0xFFFFFFFFu), worker);
    // Release: the task's writes happen before run() sees its count reach zero.
    if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_all();
    claim = next_.load(std::memory_order_relaxed);
  }
}

void ThreadPool::run(int count, Task task, void* context) {
  if (workers_.empty() || count <= 1) {
    for (int i = 0; i < count; ++i) task(context, i, 0);
    return;
  }
  const Job job{task, context, count};
  std::uint32_t generation;
  {
    std::lock_guard lock(mutex_);
    job_ = job;
    generation = generation_.fetch_add(1, std::memory_order_release) + 1;
    remaining_.store(count, std::memory_order_relaxed);
    next_.store(std::uint64_t{generation} << 32, std::memory_order_relaxed);
  }
  wake_.notify_all();  // no system call when every worker is still spinning
  drain(job, generation, 0);
  awaitRemaining();
}

void ThreadPool::awaitRemaining() {
  if (spinUntil([&] { return remaining_.load(std::memory_order_acquire) == 0; })) return;
  for (int left = remaining_.load(std::memory_order_acquire); left != 0; left = remaining_.load(std::memory_order_acquire))
    remaining_.wait(left, std::memory_order_acquire);
}

void ThreadPool::workerLoop(int worker) {
  std::uint32_t seen = 0;
  while (true) {
    spinUntil([&] { return generation_.load(std::memory_order_acquire) != seen; });
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_.load(std::memory_order_relaxed) != seen; });
      if (stopping_) return;
      seen = generation_.load(std::memory_order_relaxed);
      job = job_;
    }
    drain(job, seen, worker);
  }
}

}  // namespace softgpu::detail
