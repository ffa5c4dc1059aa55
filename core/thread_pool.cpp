#include "core/thread_pool.h"

#include <algorithm>

namespace boxcast {

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& helper : helpers_) helper.join();
}

unsigned ThreadPool::resolveThreads(unsigned requested) {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

void ThreadPool::run(unsigned workers, Task task, void* context) {
  std::lock_guard job(job_mutex_);
  uint64_t generation;
  {
    std::lock_guard lock(mutex_);
    task_ = task;
    context_ = context;
    participants_ = workers;
    pending_ = workers - 1;
    generation = ++generation_;
  }
  // Started under job_mutex_ and told the current generation, so a new helper joins this job.
  while (helpers_.size() + 1 < workers) {
    const unsigned index = static_cast<unsigned>(helpers_.size()) + 1;
    helpers_.emplace_back([this, index, generation] { serve(index, generation - 1); });
  }
  wake_.notify_all();
  task(context, 0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
}

void ThreadPool::serve(unsigned index, uint64_t seen) {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    if (index >= participants_) continue;
    const Task task = task_;
    void* const context = context_;
    lock.unlock();
    task(context, index);
    lock.lock();
    if (--pending_ == 0) done_.notify_one();
  }
}

}  // namespace boxcast
