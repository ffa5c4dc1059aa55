// Frustum culling and front-to-back sorting of impostor instances.
//
// Planes: Gribb & Hartmann, "Fast Extraction of Viewing Frustum Planes from the World-View-
// Projection Matrix" (2001), for Vulkan's clip volume -w <= x, y <= w, 0 <= z <= w. Under the
// runtime's reversed-Z infinite projection clip z = near and clip w = view depth, so w - z >= 0 is
// the near plane (view depth >= near) and z >= 0 has a zero normal (the far plane at infinity),
// which is dropped.
//
// Sorting: LSD radix sort, 3 passes of 11-bit digits over 32-bit keys (Terdiman, "Radix Sort
// Revisited", 2000), parallel in the manner of Satish, Harris & Garland ("Designing Efficient
// Sorting Algorithms for Manycore GPUs", 2009): each thread histograms its own slice, one
// exclusive scan in (digit, thread) order gives every thread its write offsets, and the scatter
// stays stable. The first pass reads the culled survivors straight from each thread's slice, so
// compaction costs no extra pass.
#include "runtime/visibility.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <glm/gtc/matrix_access.hpp>

namespace boxcast {

// The caller is worker 0 of every job; helpers wait on a condition variable between jobs.
class VisibilityWorkers {
 public:
  using Task = void (*)(void* context, unsigned worker);

  VisibilityWorkers() = default;
  VisibilityWorkers(const VisibilityWorkers&) = delete;
  VisibilityWorkers& operator=(const VisibilityWorkers&) = delete;
  ~VisibilityWorkers() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& helper : helpers_) helper.join();
  }

  // Runs task(context, w) for every w < workers and returns when all have finished.
  void run(unsigned workers, Task task, void* context) {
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

 private:
  void serve(unsigned index, uint64_t seen) {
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

namespace {

constexpr int kDigitBits = 11;
constexpr uint32_t kDigitCount = 1u << kDigitBits;
constexpr int kPasses = 3;  // 11 + 11 + 10 bits
constexpr unsigned kMaxThreads = 64;
// Below this many instances per thread, waking a helper costs more than it saves.
constexpr uint32_t kMinInstancesPerThread = 16384;

unsigned threadCount(unsigned requested, uint32_t n) {
  const unsigned wanted = requested ? requested : std::max(1u, std::thread::hardware_concurrency());
  return std::min({wanted, kMaxThreads, std::max(1u, n / kMinInstancesPerThread)});
}

uint32_t sliceBegin(uint32_t n, unsigned slices, unsigned slice) {
  return static_cast<uint32_t>(uint64_t(n) * slice / slices);
}

// Maps a float to an unsigned integer of the same order: positive floats get the sign bit set,
// negative floats are inverted (Herf, "Radix Tricks", 2001). A sphere that straddles the near
// plane may have its centre behind the eye, so negative depths must sort too.
uint32_t orderedBits(float f) {
  const uint32_t u = std::bit_cast<uint32_t>(f);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

// Key layout: pack index in the top pack_bits, the view depth's ordered bits (low bits dropped)
// below. With 3 packs 30 depth bits remain: a relative depth resolution of 2^-21.
uint32_t sortKey(uint32_t pack, float depth, int pack_bits) {
  const uint32_t depth_key = orderedBits(depth) >> pack_bits;
  return pack_bits == 0 ? depth_key : (pack << (32 - pack_bits)) | depth_key;
}

template <class Body>
void parallelFor(VisibilityWorkers* workers, unsigned count, Body& body) {
  if (count == 1) {
    body(0u);
    return;
  }
  workers->run(
      count, [](void* context, unsigned w) { (*static_cast<Body*>(context))(w); }, &body);
}

// Turns per-thread digit counts into per-thread write offsets (exclusive scan, digit-major so
// the scatter is stable). Returns true when one digit holds every key: the pass would not move
// anything.
bool scanDigits(uint32_t* histograms, unsigned threads, uint32_t total) {
  uint32_t running = 0;
  bool one_digit = false;
  for (uint32_t digit = 0; digit < kDigitCount; ++digit) {
    const uint32_t before = running;
    for (unsigned t = 0; t < threads; ++t) {
      uint32_t& slot = histograms[t * kDigitCount + digit];
      const uint32_t count = slot;
      slot = running;
      running += count;
    }
    one_digit |= running - before == total;
  }
  return one_digit;
}

}  // namespace

Frustum Frustum::fromViewProjection(const glm::mat4& view_proj) {
  const glm::vec4 x = glm::row(view_proj, 0), y = glm::row(view_proj, 1);
  const glm::vec4 z = glm::row(view_proj, 2), w = glm::row(view_proj, 3);
  const glm::vec4 candidates[6] = {w + x, w - x, w + y, w - y, z, w - z};
  float longest = 0.0f;
  for (const glm::vec4& c : candidates) longest = std::max(longest, glm::length(glm::vec3(c)));
  Frustum frustum;
  for (const glm::vec4& c : candidates) {
    const float length = glm::length(glm::vec3(c));
    if (length <= 1e-6f * longest) continue;  // the far plane at infinity
    frustum.planes[frustum.plane_count++] = c / length;
  }
  return frustum;
}

// Plane-by-plane test: exact against each plane, conservative near the frustum's edges and corners
// (a sphere outside two planes' intersection but inside each may be kept), as usual for culling.
bool Frustum::intersectsSphere(const glm::vec3& centre, float radius) const {
  for (int i = 0; i < plane_count; ++i) {
    const float distance = glm::dot(glm::vec3(planes[i]), centre) + planes[i].w;
    if (!(distance >= -radius)) return false;  // written so that a NaN centre is culled
  }
  return true;
}

void cullAndSortFrontToBack(std::span<const InstanceData> instances,
                            std::span<const float> pack_radius, const glm::mat4& view,
                            const glm::mat4& view_proj, VisibleSet& out,
                            VisibilityScratch& scratch, unsigned threads) {
  assert(instances.size() < 0xFFFFFFFFu);
  const uint32_t n = static_cast<uint32_t>(instances.size());
  const uint32_t pack_count = static_cast<uint32_t>(pack_radius.size());
  const int pack_bits = std::bit_width(pack_count > 1 ? pack_count - 1 : 0u);
  const Frustum frustum = Frustum::fromViewProjection(view_proj);
  const glm::vec4 depth_row = -glm::row(view, 2);  // view depth = -z_view, positive ahead

  const unsigned cull_threads = threadCount(threads, n);
  if (cull_threads > 1 && !scratch.workers) scratch.workers = std::make_shared<VisibilityWorkers>();
  VisibilityWorkers* workers = scratch.workers.get();
  for (std::vector<uint32_t>* v : {&scratch.keys, &scratch.keys_tmp, &scratch.order,
                                   &scratch.order_tmp}) {
    if (v->size() < n) v->resize(n);
  }
  if (scratch.histograms.size() < cull_threads * kDigitCount) {
    scratch.histograms.resize(cull_threads * kDigitCount);
  }
  uint32_t* histograms = scratch.histograms.data();

  // Cull: thread t keeps its survivors at the front of its slice of keys_tmp/order_tmp and counts
  // the first digit of their keys.
  auto cull = [&](unsigned t) {
    uint32_t* histogram = histograms + t * kDigitCount;
    std::fill(histogram, histogram + kDigitCount, 0u);
    uint32_t kept = sliceBegin(n, cull_threads, t);
    const uint32_t end = sliceBegin(n, cull_threads, t + 1);
    for (uint32_t i = sliceBegin(n, cull_threads, t); i < end; ++i) {
      const InstanceData& instance = instances[i];
      const float pack_value = instance.scale_pack.w;
      if (!(pack_value >= 0.0f && pack_value < float(pack_count))) continue;  // no pack to draw
      const uint32_t pack = static_cast<uint32_t>(pack_value);
      const glm::vec3 centre(instance.position_phase);
      const glm::vec3 scale = glm::abs(glm::vec3(instance.scale_pack));
      const float radius = pack_radius[pack] * std::max({scale.x, scale.y, scale.z});
      if (!frustum.intersectsSphere(centre, radius)) continue;
      const uint32_t key = sortKey(pack, glm::dot(depth_row, glm::vec4(centre, 1.0f)), pack_bits);
      scratch.keys_tmp[kept] = key;
      scratch.order_tmp[kept] = i;
      ++kept;
      ++histogram[key & (kDigitCount - 1)];
    }
  };
  parallelFor(workers, cull_threads, cull);

  // Source slice of each thread for the pass about to scatter.
  std::array<uint32_t, kMaxThreads + 1> slice_begin{}, slice_end{};
  uint32_t total = 0;
  for (unsigned t = 0; t < cull_threads; ++t) {
    uint32_t kept = 0;
    for (uint32_t d = 0; d < kDigitCount; ++d) kept += histograms[t * kDigitCount + d];
    slice_begin[t] = sliceBegin(n, cull_threads, t);
    slice_end[t] = slice_begin[t] + kept;
    total += kept;
  }

  uint32_t* src_keys = scratch.keys_tmp.data();
  uint32_t* src_order = scratch.order_tmp.data();
  uint32_t* dst_keys = scratch.keys.data();
  uint32_t* dst_order = scratch.order.data();
  unsigned pass_threads = cull_threads;
  for (int pass = 0; pass < kPasses; ++pass) {
    const int shift = pass * kDigitBits;
    if (pass > 0) {
      pass_threads = threadCount(threads, total);
      for (unsigned t = 0; t < pass_threads; ++t) {
        slice_begin[t] = sliceBegin(total, pass_threads, t);
        slice_end[t] = sliceBegin(total, pass_threads, t + 1);
      }
      auto count_digits = [&](unsigned t) {
        uint32_t* histogram = histograms + t * kDigitCount;
        std::fill(histogram, histogram + kDigitCount, 0u);
        for (uint32_t i = slice_begin[t]; i < slice_end[t]; ++i) {
          ++histogram[(src_keys[i] >> shift) & (kDigitCount - 1)];
        }
      };
      parallelFor(workers, pass_threads, count_digits);
    }
    // The first pass always scatters: it also gathers the survivors into one run.
    if (scanDigits(histograms, pass_threads, total) && pass > 0) continue;
    auto scatter = [&](unsigned t) {
      uint32_t* offsets = histograms + t * kDigitCount;
      for (uint32_t i = slice_begin[t]; i < slice_end[t]; ++i) {
        const uint32_t key = src_keys[i];
        const uint32_t at = offsets[(key >> shift) & (kDigitCount - 1)]++;
        dst_keys[at] = key;
        dst_order[at] = src_order[i];
      }
    };
    parallelFor(workers, pass_threads, scatter);
    std::swap(src_keys, dst_keys);
    std::swap(src_order, dst_order);
  }

  out.instances.resize(total);
  const unsigned gather_threads = threadCount(threads, total);
  auto gather = [&](unsigned t) {
    const uint32_t end = sliceBegin(total, gather_threads, t + 1);
    // The reads are random (sorted order is unrelated to input order): fetch ahead.
    constexpr uint32_t kAhead = 16;
    for (uint32_t i = sliceBegin(total, gather_threads, t); i < end; ++i) {
      if (i + kAhead < end) __builtin_prefetch(&instances[src_order[i + kAhead]]);
      out.instances[i] = instances[src_order[i]];
    }
  };
  parallelFor(workers, gather_threads, gather);

  // Keys are sorted and the pack sits in their top bits: each group starts at a lower bound.
  out.pack_offsets.resize(pack_count + 1);
  out.pack_offsets[0] = 0;
  for (uint32_t p = 1; p < pack_count; ++p) {
    const uint32_t first_key = p << (32 - pack_bits);
    out.pack_offsets[p] =
        static_cast<uint32_t>(std::lower_bound(src_keys, src_keys + total, first_key) - src_keys);
  }
  out.pack_offsets[pack_count] = total;
}

}  // namespace boxcast
