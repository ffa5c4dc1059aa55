// Frustum culling and front-to-back sorting of impostor instances.
//
// Planes: Gribb & Hartmann, "Fast Extraction of Viewing Frustum Planes from the World-View-
// Projection Matrix" (2001), for Vulkan's clip volume -w <= x, y <= w, 0 <= z <= w. Under the
// runtime's reversed-Z infinite projection clip z = near and clip w = view depth, so w - z >= 0 is
// the near plane (view depth >= near) and z >= 0 has a zero normal (the far plane at infinity),
// which is dropped.
//
// Sorting: LSD radix sort with 11-bit digits (Terdiman, "Radix Sort Revisited", 2000), parallel in
// the manner of Satish, Harris & Garland ("Designing Efficient Sorting Algorithms for Manycore
// GPUs", 2009): each thread histograms its own slice, an exclusive scan in (digit, thread) order
// gives every thread its write offsets, and the scatter stays stable.
//
// Why it is shaped this way (250k instances, ~92 % visible, must take well under 2 ms on 2 cores):
// - The key is only 22 bits (pack, then depth quantised linearly over the visible depth range), so
//   two passes sort it. The range is known only after culling, so the cull stores raw depths and
//   a key pass over the compact survivors (in cache, ~2 MB) turns them into keys.
// - 64-bit items (key << 32 | index) move through the passes, one store each, not the 64-byte
//   instances; the instances are gathered once at the end, or not at all: in draw-order mode
//   (cullAndSortDrawOrder, what the renderer draws through) the last pass writes 4-byte indices,
//   which took 250k instances from 2.4 to 1.6 ms on two cores (the gather was 0.7 ms of it).
// - Each scatter also counts the next pass's digit per destination slice (it knows where each item
//   lands), so no pass re-reads the data only to histogram it.
// - The whole frame is one job on the pool; its phases are separated by a spinning barrier, as a
//   condition-variable wake-up per phase costs tens of microseconds.
#include "runtime/visibility.h"

#include "core/thread_pool.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include "core/contract.h"
#include <limits>
#include <thread>

#include <glm/gtc/matrix_access.hpp>
#include <stdexcept>
#include <string>

// SSE is the x86-64 baseline; elsewhere (arm64), or built with -DBOXCAST_SIMD=OFF, the scalar
// loops do all the work, with the same result bit for bit.
#if defined(__SSE2__) && !defined(BOXCAST_NO_SIMD)
#define BOXCAST_SSE 1
#include <immintrin.h>
#else
#define BOXCAST_SSE 0
#endif

namespace boxcast {

namespace {

constexpr int kDigitBits = 11;
constexpr uint32_t kDigitCount = 1u << kDigitBits;
constexpr unsigned kMaxThreads = 64;
// Instances per thread, at least (ThreadPool::workersFor).
constexpr uint32_t kMinInstancesPerThread = 16384;

unsigned threadCount(unsigned requested, uint32_t n) {
  return std::min(kMaxThreads, ThreadPool::workersFor(requested, n, kMinInstancesPerThread));
}

int packBits(uint32_t pack_count) { return std::bit_width(pack_count > 1 ? pack_count - 1 : 0u); }

// A hint to the core that this thread is spinning.
inline void cpuRelax() {
#if BOXCAST_SSE
  _mm_pause();
#elif defined(__aarch64__)
  __asm__ __volatile__("yield");
#endif
}

// Separates the phases of one job. Spins briefly (the phases are balanced, so the other thread is
// usually microseconds away), then yields so that an oversubscribed machine still progresses.
class SpinBarrier {
 public:
  explicit SpinBarrier(unsigned count) : count_(count) {}
  void wait() {
    if (count_ == 1) return;
    const unsigned phase = phase_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
      arrived_.store(0, std::memory_order_relaxed);  // nobody arrives again before phase_ moves
      phase_.store(phase + 1, std::memory_order_release);
      return;
    }
    for (unsigned spin = 0; phase_.load(std::memory_order_acquire) == phase; ++spin) {
      if (spin < 2048) {
        cpuRelax();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  const unsigned count_;
  std::atomic<unsigned> arrived_{0}, phase_{0};
};

// The survivors' view depths, as the sort keys quantise them: key = floor((depth - lo) * scale),
// at most max_key.
struct DepthRange {
  float lo = 0.0f, scale = 0.0f, max_key = 0.0f;
};

// Everything one frame's job shares; per-thread results live in arrays indexed by thread.
struct Job {
  std::span<const InstanceData> instances;
  std::span<const float> pack_radius;
  Frustum frustum;
  glm::vec4 depth_row;
  uint32_t n = 0, pack_count = 0;
  int depth_bits = 0, passes = 0;
  unsigned threads = 1;
  bool use_std_sort = false;
  // Draw-order mode (cullAndSortDrawOrder): the indices of the sorted survivors go here instead of
  // a gather of their instances. With `direct_order` the last radix pass writes them itself (the
  // pack bits all lie in its digit, so the groups' offsets come from its histogram, into
  // group_offsets); else they are read off the sorted items like a gather.
  uint32_t* order = nullptr;
  bool direct_order = false;
  uint32_t* group_offsets = nullptr;
  // Called by thread 0 once the survivors are counted; returns where to write them.
  InstanceData* (*destination)(void* context, uint32_t total) = nullptr;
  void* destination_context = nullptr;

  uint64_t* items = nullptr;      // pass ping-pong buffers, n each
  uint64_t* items_tmp = nullptr;
  uint32_t* packs = nullptr;
  uint32_t* histograms = nullptr;  // first: [thread][digit]; next: 2 x [thread][slice][digit]
  SpinBarrier* barrier = nullptr;

  std::array<uint32_t, kMaxThreads> kept{};
  // Instances that cannot be drawn: no such pack, or a scale that is not positive on every axis.
  std::array<uint32_t, kMaxThreads> refused{};
  std::array<float, kMaxThreads> near{}, far{};
  uint32_t total = 0;
  float depth_min = 0.0f, depth_scale = 0.0f, depth_max_key = 0.0f;
  InstanceData* out = nullptr;
  const uint64_t* sorted = nullptr;

  uint32_t* firstHistogram(unsigned t) const { return histograms + t * kDigitCount; }
  uint32_t* nextHistogram(int buffer, unsigned t, unsigned slice) const {
    return histograms + threads * kDigitCount +
           ((buffer * threads + t) * threads + slice) * kDigitCount;
  }
  uint32_t passSliceBegin(unsigned slice) const { return sliceBegin(total, threads, slice); }

  void run(unsigned t);
  // The pieces of run(), in its order; each thread calls them for its own slice.
  DepthRange mergeSlices(unsigned t);
  void writeSortKeys(unsigned t, const DepthRange& range);
  void digitOffsets(int pass, unsigned t, uint32_t* offsets) const;
  void gatherSlice(const uint64_t* src, uint32_t begin, uint32_t gather_end);
};

// Culls thread t's slice: its survivors go to the front of the slice of items_tmp as
// (depth bits << 32 | index), their packs to `packs`; notes the survivors' depth range.
//
// Four instances at a time in SSE (the x86-64 baseline), lanes transposed from the instances. Every
// arithmetic step is the scalar one, in the scalar order (Frustum::intersectsSphere, glm::dot), so
// the result is bit-for-bit the scalar loop's, which still handles the slice's tail (and, without
// SSE, the whole slice).
//
// An instance is drawable when its pack exists and its scale is positive on every axis (a mirror
// would flip the box's winding, and the passes cull faces by winding); the others are counted,
// and cullAndSort refuses the frame.
void cullSlice(Job& job, unsigned t) {
  const uint32_t begin = sliceBegin(job.n, job.threads, t), end = sliceBegin(job.n, job.threads, t + 1);
  const Frustum frustum = job.frustum;  // a local copy: no aliasing with the stores below
  const glm::vec4 depth_row = job.depth_row;
  const float pack_limit = float(job.pack_count);
  const float* pack_radius = job.pack_radius.data();
  const InstanceData* instances = job.instances.data();
  uint64_t* items = job.items_tmp;
  uint32_t* packs = job.packs;
  const float inf = std::numeric_limits<float>::infinity();
  uint32_t kept = begin, refused = 0;
  uint32_t i = begin;
  float near = inf, far = -inf;

#if BOXCAST_SSE
  const int plane_count = frustum.plane_count;
  __m128 px[6], py[6], pz[6], pw[6];
  for (int k = 0; k < plane_count; ++k) {
    px[k] = _mm_set1_ps(frustum.planes[k].x);
    py[k] = _mm_set1_ps(frustum.planes[k].y);
    pz[k] = _mm_set1_ps(frustum.planes[k].z);
    pw[k] = _mm_set1_ps(frustum.planes[k].w);
  }
  const __m128 dx = _mm_set1_ps(depth_row.x), dy = _mm_set1_ps(depth_row.y);
  const __m128 dz = _mm_set1_ps(depth_row.z), dw = _mm_set1_ps(depth_row.w);
  const __m128 zero = _mm_setzero_ps(), limit = _mm_set1_ps(pack_limit);
  __m128 near4 = _mm_set1_ps(inf), far4 = _mm_set1_ps(-inf);
  for (; i + 4 <= end; i += 4) {
    const float* base = reinterpret_cast<const float*>(instances + i);
    constexpr int kStride = sizeof(InstanceData) / sizeof(float);
    __m128 x = _mm_loadu_ps(base), y = _mm_loadu_ps(base + kStride);
    __m128 z = _mm_loadu_ps(base + 2 * kStride), w = _mm_loadu_ps(base + 3 * kStride);
    _MM_TRANSPOSE4_PS(x, y, z, w);  // x, y, z: centres; w: time offsets (unused)
    __m128 sx = _mm_loadu_ps(base + 8), sy = _mm_loadu_ps(base + kStride + 8);
    __m128 sz = _mm_loadu_ps(base + 2 * kStride + 8), pack4 = _mm_loadu_ps(base + 3 * kStride + 8);
    _MM_TRANSPOSE4_PS(sx, sy, sz, pack4);
    // pack >= 0 && pack < count and every scale > 0: false for NaN too.
    __m128 keep = _mm_and_ps(_mm_cmpge_ps(pack4, zero), _mm_cmplt_ps(pack4, limit));
    keep = _mm_and_ps(keep, _mm_and_ps(_mm_cmpgt_ps(sx, zero), _mm_and_ps(_mm_cmpgt_ps(sy, zero), _mm_cmpgt_ps(sz, zero))));
    int lanes = _mm_movemask_ps(keep);
    refused += 4 - unsigned(std::popcount(unsigned(lanes)));
    if (lanes == 0) continue;
    alignas(16) int32_t pack_index[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(pack_index),
                    _mm_and_si128(_mm_cvttps_epi32(pack4), _mm_castps_si128(keep)));
    const __m128 lane_radius = _mm_setr_ps(pack_radius[pack_index[0]], pack_radius[pack_index[1]],
                                           pack_radius[pack_index[2]], pack_radius[pack_index[3]]);
    // std::max({a, b, c}) keeps the first of equals and ignores a NaN after the first: max(b, a)
    // in SSE returns its second operand when unordered, as std::max returns its first.
    const __m128 largest = _mm_max_ps(sz, _mm_max_ps(sy, sx));
    const __m128 minus_radius = _mm_xor_ps(_mm_mul_ps(lane_radius, largest), _mm_set1_ps(-0.0f));
    for (int k = 0; k < plane_count; ++k) {
      const __m128 distance = _mm_add_ps(
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(px[k], x), _mm_mul_ps(py[k], y)), _mm_mul_ps(pz[k], z)),
          pw[k]);
      keep = _mm_and_ps(keep, _mm_cmpge_ps(distance, minus_radius));  // false for NaN
    }
    lanes = _mm_movemask_ps(keep);
    if (lanes == 0) continue;
    const __m128 depth = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, dx), _mm_mul_ps(y, dy)),
                                    _mm_add_ps(_mm_mul_ps(z, dz), dw));
    near4 = _mm_min_ps(near4, _mm_or_ps(_mm_and_ps(keep, depth), _mm_andnot_ps(keep, near4)));
    far4 = _mm_max_ps(far4, _mm_or_ps(_mm_and_ps(keep, depth), _mm_andnot_ps(keep, far4)));
    alignas(16) uint32_t depth_bits[4];
    _mm_store_ps(reinterpret_cast<float*>(depth_bits), depth);
    while (lanes) {
      const int lane = std::countr_zero(unsigned(lanes));
      lanes &= lanes - 1;
      items[kept] = (uint64_t(depth_bits[lane]) << 32) | (i + lane);
      packs[kept] = uint32_t(pack_index[lane]);
      ++kept;
    }
  }
  alignas(16) float lanes_near[4], lanes_far[4];
  _mm_store_ps(lanes_near, near4);
  _mm_store_ps(lanes_far, far4);
  near = std::min({lanes_near[0], lanes_near[1], lanes_near[2], lanes_near[3]});
  far = std::max({lanes_far[0], lanes_far[1], lanes_far[2], lanes_far[3]});
#endif

  for (; i < end; ++i) {
    const InstanceData& instance = instances[i];
    const float pack_value = instance.scale_pack.w;
    const glm::vec3 scale(instance.scale_pack);
    if (!(pack_value >= 0.0f && pack_value < pack_limit && scale.x > 0.0f && scale.y > 0.0f && scale.z > 0.0f)) {
      ++refused;
      continue;
    }
    const uint32_t pack = static_cast<uint32_t>(pack_value);
    const glm::vec3 centre(instance.position_phase);
    const float radius = instanceBoundingRadius(instance, pack_radius[pack]);  // scale > 0 checked above
    if (!frustum.intersectsSphere(centre, radius)) continue;
    const float depth = glm::dot(depth_row, glm::vec4(centre, 1.0f));
    near = std::min(near, depth);
    far = std::max(far, depth);
    items[kept] = (uint64_t(std::bit_cast<uint32_t>(depth)) << 32) | i;
    packs[kept] = pack;
    ++kept;
  }
  job.kept[t] = kept - begin;
  job.refused[t] = refused;
  job.near[t] = near;
  job.far[t] = far;
}

// Every thread merges the per-thread results itself: cheaper than another barrier. Thread 0
// publishes the totals (and asks for the destination).
DepthRange Job::mergeSlices(unsigned t) {
  uint32_t survivors = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (unsigned u = 0; u < threads; ++u) {
    survivors += kept[u];
    lo = std::min(lo, near[u]);
    hi = std::max(hi, far[u]);
  }
  const uint32_t max_key = (1u << depth_bits) - 1;
  // Linear over [lo, hi] in float: a depth maps to floor((depth - lo) * scale), at most max_key.
  // The range is taken in double so that an extreme one does not overflow.
  const double range = double(hi) - double(lo);
  const float scale = range > 0.0 ? float(double(max_key) / range) : 0.0f;
  const float max_key_f = float(max_key);
  if (t == 0) {
    total = survivors;
    depth_min = lo;
    depth_scale = scale;
    depth_max_key = max_key_f;
    if (destination) out = destination(destination_context, survivors);
  }
  return {lo, scale, max_key_f};
}

// Keys, in place over thread t's survivors, and the first digit's histogram.
void Job::writeSortKeys(unsigned t, const DepthRange& range) {
  const float lo = range.lo, scale = range.scale, max_key_f = range.max_key;
  const uint32_t cull_begin = sliceBegin(n, threads, t), cull_end = cull_begin + kept[t];
  // One thread reads the whole input in each pass, so it counts every pass's digit here, where
  // the keys are in cache anyway; several threads get the later passes' counts from the scatters.
  const bool count_all_here = threads == 1;
  uint32_t* histogram = firstHistogram(t);
  std::fill(histogram, histogram + kDigitCount, 0u);
  uint32_t* second = nextHistogram(0, 0, 0);
  uint32_t* third = nextHistogram(1, 0, 0);
  if (count_all_here) {
    std::fill(second, second + kDigitCount, 0u);
    std::fill(third, third + kDigitCount, 0u);
  }
  for (uint32_t i = cull_begin; i < cull_end; ++i) {
    const uint64_t item = items_tmp[i];
    const float depth = std::bit_cast<float>(uint32_t(item >> 32));
    const float scaled = (depth - lo) * scale;  // >= 0: depth >= lo and rounding is monotonic
    // Written so that anything out of range (or NaN) lands on max_key, never converts as UB.
    const uint32_t q = uint32_t(scaled < max_key_f ? scaled : max_key_f);
    const uint32_t key = (packs[i] << depth_bits) | q;
    items_tmp[i] = (uint64_t(key) << 32) | uint32_t(item);
    ++histogram[key & (kDigitCount - 1)];
    if (count_all_here) {
      ++second[(key >> kDigitBits) & (kDigitCount - 1)];
      ++third[(key >> (2 * kDigitBits)) & (kDigitCount - 1)];
    }
  }
}

// Where thread t scatters each digit of this pass: pass 0 from the per-thread histograms of the
// cull slices, later passes from the counts the previous scatter made per destination slice.
void Job::digitOffsets(int pass, unsigned t, uint32_t* offsets) const {
  uint32_t running = 0;
  if (pass == 0) {
    for (uint32_t d = 0; d < kDigitCount; ++d) {
      for (unsigned u = 0; u < threads; ++u) {
        if (u == t) offsets[d] = running;
        running += firstHistogram(u)[d];
      }
    }
    return;
  }
  const int buffer = (pass - 1) & 1;
  for (uint32_t d = 0; d < kDigitCount; ++d) {
    for (unsigned s = 0; s < threads; ++s) {
      if (s == t) offsets[d] = running;
      for (unsigned u = 0; u < threads; ++u) running += nextHistogram(buffer, u, s)[d];
    }
  }
}

// Gather: the reads are random (sorted order is unrelated to input order), so fetch ahead.
void Job::gatherSlice(const uint64_t* src, uint32_t begin, uint32_t gather_end) {
  const InstanceData* from = instances.data();
  InstanceData* to = out;
  constexpr uint32_t kAhead = 40;
  for (uint32_t i = begin; i < gather_end; ++i) {
    if (i + kAhead < gather_end) {
      const char* ahead = reinterpret_cast<const char*>(from + uint32_t(src[i + kAhead]));
      __builtin_prefetch(ahead);
      __builtin_prefetch(ahead + sizeof(InstanceData) - 1);  // it may straddle two lines
    }
    to[i] = from[uint32_t(src[i])];
  }
}

void Job::run(unsigned t) {
  cullSlice(*this, t);
  barrier->wait();
  writeSortKeys(t, mergeSlices(t));
  barrier->wait();

  if (use_std_sort) {  // one thread (see cullAndSort): the survivors are items_tmp[0, total)
    std::sort(items_tmp, items_tmp + total);
    sorted = items_tmp;
  }
  const uint32_t cull_begin = sliceBegin(n, threads, t), cull_end = cull_begin + kept[t];
  const bool count_all_here = threads == 1;
  std::array<uint32_t, kMaxThreads + 1> bounds{};
  for (unsigned s = 0; s <= threads; ++s) bounds[s] = passSliceBegin(s);
  uint32_t offsets[kDigitCount];
  uint64_t* src = items_tmp;
  uint64_t* dst = items;
  for (int pass = 0; pass < (use_std_sort ? 0 : passes); ++pass) {
    const int shift = 32 + pass * kDigitBits;
    // Pass 0 reads this thread's cull slice, later passes its slice of the previous pass's output.
    const uint32_t begin = pass == 0 ? cull_begin : bounds[t], end = pass == 0 ? cull_end : bounds[t + 1];
    digitOffsets(pass, t, offsets);
    const bool count_next = pass + 1 < passes && !count_all_here;
    if (pass + 1 == passes && direct_order) {
      // Thread 0's offsets are where each digit starts overall; a group starts at its pack's
      // first digit.
      if (t == 0) {
        const int digit_shift = shift - 32;
        for (uint32_t p = 0; p < pack_count; ++p) group_offsets[p] = offsets[(p << depth_bits) >> digit_shift];
      }
      for (uint32_t i = begin; i < end; ++i) {
        const uint64_t item = src[i];
        order[offsets[(item >> shift) & (kDigitCount - 1)]++] = uint32_t(item);
      }
      return;  // the pool's join publishes the writes
    }
    if (count_next) {
      const int buffer = pass & 1;
      std::fill(nextHistogram(buffer, t, 0), nextHistogram(buffer, t, 0) + threads * kDigitCount,
                0u);
      uint32_t* next = nextHistogram(buffer, t, 0);
      for (uint32_t i = begin; i < end; ++i) {
        const uint64_t item = src[i];
        const uint32_t at = offsets[(item >> shift) & (kDigitCount - 1)]++;
        dst[at] = item;
        unsigned slice = 0;  // which thread reads `at` in the next pass
        for (unsigned s = 1; s < threads; ++s) slice += at >= bounds[s];
        ++next[slice * kDigitCount + ((item >> (shift + kDigitBits)) & (kDigitCount - 1))];
      }
    } else {
      for (uint32_t i = begin; i < end; ++i) {
        const uint64_t item = src[i];
        dst[offsets[(item >> shift) & (kDigitCount - 1)]++] = item;
      }
    }
    barrier->wait();
    std::swap(src, dst);
  }
  if (t == 0) sorted = src;
  if (order) {
    for (uint32_t i = bounds[t]; i < bounds[t + 1]; ++i) order[i] = uint32_t(src[i]);
    return;
  }

  gatherSlice(src, bounds[t], bounds[t + 1]);
}

// Names the first instance the cull could not draw (cullSlice), and how many there were.
[[noreturn]] void refuseUndrawable(std::span<const InstanceData> instances, uint32_t pack_count, uint32_t refused) {
  for (size_t i = 0; i < instances.size(); ++i) {
    const glm::vec4& s = instances[i].scale_pack;
    const std::string which = "instance " + std::to_string(i) + " (one of " + std::to_string(refused) + " refused): ";
    if (!(s.w >= 0.0f && s.w < float(pack_count)))
      throw std::invalid_argument(which + "pack " + std::to_string(s.w) + ", but there are " +
                                  std::to_string(pack_count) + " packs");
    if (!(s.x > 0.0f && s.y > 0.0f && s.z > 0.0f))
      throw std::invalid_argument(which + "scale (" + std::to_string(s.x) + ", " + std::to_string(s.y) + ", " +
                                  std::to_string(s.z) + ") must be positive on every axis (a mirrored box would be culled by its winding)");
  }
  throw std::logic_error("cullAndSort counted refused instances it cannot find");
}

// Runs the frame; returns the sorted items (valid until the scratch is used again) and the count.
uint32_t cullAndSort(std::span<const InstanceData> instances, std::span<const float> pack_radius,
                     const glm::mat4& view, const glm::mat4& view_proj, VisibilityScratch& scratch,
                     unsigned threads,
                     InstanceData* (*destination)(void*, uint32_t), void* destination_context,
                     std::span<uint32_t> pack_offsets, uint32_t* order = nullptr) {
  BC_REQUIRE(instances.size() < 0xFFFFFFFFu);
  Job job;
  job.instances = instances;
  job.pack_radius = pack_radius;
  job.n = static_cast<uint32_t>(instances.size());
  job.pack_count = static_cast<uint32_t>(pack_radius.size());
  job.depth_bits = visibilityDepthBits(job.pack_count);
  job.passes = (packBits(job.pack_count) + job.depth_bits + kDigitBits - 1) / kDigitBits;
  job.frustum = Frustum::fromViewProjection(view_proj);
  job.depth_row = -glm::row(view, 2);  // view depth = -z_view, positive ahead
  job.use_std_sort = scratch.use_std_sort;
  job.threads = job.use_std_sort ? 1 : threadCount(threads, job.n);
  job.destination = destination;
  job.destination_context = destination_context;
  job.order = order;
  job.direct_order = order && !job.use_std_sort && job.depth_bits >= (job.passes - 1) * kDigitBits;
  job.group_offsets = pack_offsets.data();

  if (job.threads > 1 && !scratch.workers) scratch.workers = std::make_shared<ThreadPool>();
  for (std::vector<uint64_t>* v : {&scratch.items, &scratch.items_tmp}) {
    if (v->size() < job.n) v->resize(job.n);
  }
  if (scratch.packs.size() < job.n) scratch.packs.resize(job.n);
  const size_t histogram_size = (job.threads + 2 * job.threads * job.threads) * kDigitCount;
  if (scratch.histograms.size() < histogram_size) scratch.histograms.resize(histogram_size);
  job.items = scratch.items.data();
  job.items_tmp = scratch.items_tmp.data();
  job.packs = scratch.packs.data();
  job.histograms = scratch.histograms.data();
  SpinBarrier barrier(job.threads);
  job.barrier = &barrier;

  auto body = [&job](unsigned t) { job.run(t); };
  if (job.threads == 1) {
    body(0u);
  } else {
    scratch.workers->forEachWorker(job.threads, body);
  }
  uint32_t refused = 0;
  for (unsigned t = 0; t < job.threads; ++t) refused += job.refused[t];
  if (refused > 0) refuseUndrawable(instances, job.pack_count, refused);

  const uint32_t total = job.total;
  pack_offsets[job.pack_count] = total;
  if (job.direct_order) return total;  // the last pass set the groups' offsets
  // Keys are sorted and the pack sits in their top bits: each group starts at a lower bound.
  const uint64_t* sorted = job.sorted;
  pack_offsets[0] = 0;
  for (uint32_t p = 1; p < job.pack_count; ++p) {
    const uint64_t first_item = uint64_t(p) << (32 + job.depth_bits);
    pack_offsets[p] = static_cast<uint32_t>(std::lower_bound(sorted, sorted + total, first_item) -
                                            sorted);
  }
  return total;
}

}  // namespace

bool visibilityUsesSimd() { return BOXCAST_SSE != 0; }

int visibilityDepthBits(uint32_t pack_count) {
  // Up to 1024 packs the key fits two digits; beyond, three digits of 32-bit keys.
  const int pack_bits = packBits(pack_count);
  return pack_bits <= 2 * kDigitBits - 12 ? kSortKeyBits - pack_bits : 32 - pack_bits;
}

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
  out.pack_offsets.resize(pack_radius.size() + 1);
  auto resize = [](void* context, uint32_t total) {
    std::vector<InstanceData>& v = *static_cast<std::vector<InstanceData>*>(context);
    v.resize(total);
    return v.data();
  };
  cullAndSort(instances, pack_radius, view, view_proj, scratch, threads, resize,
              &out.instances, out.pack_offsets);
}

uint32_t cullAndSortDrawOrder(std::span<const InstanceData> instances, std::span<const float> pack_radius,
                              const glm::mat4& view, const glm::mat4& view_proj, std::span<uint32_t> order,
                              std::span<uint32_t> pack_offsets, VisibilityScratch& scratch, unsigned threads) {
  BC_REQUIRE(order.size() >= instances.size());
  BC_REQUIRE(pack_offsets.size() == pack_radius.size() + 1);
  return cullAndSort(instances, pack_radius, view, view_proj, scratch, threads, nullptr, nullptr,
                     pack_offsets, order.data());
}

void cullAndSortDrawOrder(std::span<const InstanceData> instances, std::span<const float> pack_radius,
                          const glm::mat4& view, const glm::mat4& view_proj, DrawOrder& out,
                          VisibilityScratch& scratch, unsigned threads) {
  out.instances = instances;
  out.order.resize(instances.size());  // as large as every survivor; shrunk to the count below
  out.pack_offsets.resize(pack_radius.size() + 1);
  const uint32_t count = cullAndSortDrawOrder(instances, pack_radius, view, view_proj, out.order,
                                              out.pack_offsets, scratch, threads);
  out.order.resize(count);
}

}  // namespace boxcast
