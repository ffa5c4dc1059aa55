// The project's one parallel facility (STYLE.md, lesson 14): persistent worker threads, started
// on first parallel use, so a frame or a simulation step spawns no threads. The CPU cull and sort
// (runtime/visibility.cpp) and the flock (demo_scenes/flock.cpp) both run on it.
//
// The caller is worker 0 of every job; helpers wait on a condition variable between jobs. Jobs
// from different callers sharing one pool run one after another.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace boxcast {

class ThreadPool {
 public:
  using Task = void (*)(void* context, unsigned worker);

  ThreadPool() = default;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool();

  // Runs task(context, w) for every w < workers (>= 1) and returns when all have finished.
  void run(unsigned workers, Task task, void* context);

  // body(w) for every w < count; one worker runs in the caller without touching the pool.
  template <class Body>
  void forEachWorker(unsigned count, Body& body) {
    if (count <= 1) {
      body(0u);
      return;
    }
    run(count, [](void* context, unsigned w) { (*static_cast<Body*>(context))(w); }, &body);
  }

  // The worker count a caller gets for `requested` (0: one per hardware thread).
  static unsigned resolveThreads(unsigned requested);
  // The workers worth waking for `items` items: resolveThreads(requested), but no more than one per
  // `min_per_worker` items (below that, waking a helper costs more than it saves), and at least one.
  static unsigned workersFor(unsigned requested, uint32_t items, uint32_t min_per_worker) {
    const uint32_t worth = items / min_per_worker;
    return std::max(1u, std::min(resolveThreads(requested), worth));
  }

 private:
  void serve(unsigned index, uint64_t seen);

  std::mutex job_mutex_;  // one job at a time
  std::mutex mutex_;      // guards everything below
  std::condition_variable wake_, done_;
  std::vector<std::thread> helpers_;
  Task task_ = nullptr;
  void* context_ = nullptr;
  unsigned participants_ = 0, pending_ = 0;
  uint64_t generation_ = 0;
  bool stopping_ = false;
};

// [begin, end) of slice `slice` of `slices` equal slices of n items.
inline uint32_t sliceBegin(uint32_t n, unsigned slices, unsigned slice) {
  return static_cast<uint32_t>(uint64_t(n) * slice / slices);
}

}  // namespace boxcast
