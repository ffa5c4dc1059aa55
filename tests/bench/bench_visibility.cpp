// Per-frame visibility cost for 250,000 asteroids: the parallel cull + radix sort against the same
// work (same cull, same keys, same gather) done with std::sort, with the gather of the instances and
// in draw-order mode (indices only, cullAndSortDrawOrder). BM_Summary prints both timings and
// the ratios in one run. The scene is the asteroid ring seen from just outside it: ~92 % of the
// instances stay visible, close to the worst case for the sort and the gather.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>

#include "core/median.h"
#include "demo_scenes/asteroid_ring.h"
#include "scene/camera.h"
#include "runtime/visibility.h"

namespace boxcast {
namespace {

constexpr uint32_t kInstances = 250000;
constexpr uint32_t kPacks = 3;
const float kPackRadius[kPacks] = {1.0f, 1.0f, 1.0f};

struct Scene {
  std::vector<InstanceData> instances;
  glm::mat4 view, view_proj;
};

const Scene& scene() {
  static const Scene s = [] {
    AsteroidRingSettings settings;
    settings.count = kInstances;
    settings.pack_count = kPacks;
    AsteroidRing ring(settings);
    ring.update(100.0);
    Camera camera;
    camera.eye = {0.0f, 6.0f, 40.0f};
    camera.target = {0.0f, 0.0f, 0.0f};
    camera.near_plane = 0.05f;
    return Scene{{ring.instances().begin(), ring.instances().end()}, camera.view(), camera.projection(16.0f / 9.0f) * camera.view()};
  }();
  return s;
}

void BM_CullAndRadixSort(benchmark::State& state) {
  const Scene& s = scene();
  VisibleSet visible;
  VisibilityScratch scratch;
  const unsigned threads = unsigned(state.range(0));
  cullAndSortFrontToBack(s.instances, kPackRadius, s.view, s.view_proj, visible, scratch, threads);
  for (auto _ : state) {
    cullAndSortFrontToBack(s.instances, kPackRadius, s.view, s.view_proj, visible, scratch,
                           threads);
    benchmark::DoNotOptimize(visible.instances.data());
  }
  state.counters["visible"] = double(visible.instances.size());
  state.counters["threads"] = threads ? threads : std::thread::hardware_concurrency();
  state.SetItemsProcessed(state.iterations() * kInstances);
}
BENCHMARK(BM_CullAndRadixSort)->Arg(1)->Arg(2)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The draw order alone (cullAndSortDrawOrder): the same cull and sort, writing the sorted indices
// instead of gathering the instances, for a renderer that draws through the order.
void BM_CullAndRadixSortDrawOrder(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<uint32_t> order(s.instances.size());
  uint32_t offsets[kPacks + 1];
  VisibilityScratch scratch;
  const unsigned threads = unsigned(state.range(0));
  uint32_t count = 0;
  for (auto _ : state) {
    count = cullAndSortDrawOrder(s.instances, kPackRadius, s.view, s.view_proj, order, offsets, scratch, threads);
    benchmark::DoNotOptimize(order.data());
  }
  state.counters["visible"] = double(count);
  state.counters["threads"] = threads;
}
BENCHMARK(BM_CullAndRadixSortDrawOrder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same draw order through std::sort (one thread, same cull and keys): like for like.
void BM_CullAndStdSortDrawOrder(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<uint32_t> order(s.instances.size());
  uint32_t offsets[kPacks + 1];
  VisibilityScratch scratch;
  scratch.use_std_sort = true;
  for (auto _ : state) {
    cullAndSortDrawOrder(s.instances, kPackRadius, s.view, s.view_proj, order, offsets, scratch, 1);
    benchmark::DoNotOptimize(order.data());
  }
}
BENCHMARK(BM_CullAndStdSortDrawOrder)->Unit(benchmark::kMillisecond)->UseRealTime();

// The std::sort side (VisibilityScratch::use_std_sort) runs the library's own cull, keys and
// gather, one thread, with std::sort on the same 64-bit items (key << 32 | index) in place of the
// radix passes: like for like. The helpers below recompute the items (the same cull and the same
// 22-bit keys) for the std::sort-only and gather-only timings.
struct Baseline {
  std::vector<uint64_t> items, unsorted;
  std::vector<float> depths;
  VisibleSet visible;
};

// Cull and keys, as the library computes them.
void cullAndKeys(const Scene& s, Baseline& b) {
  const Frustum frustum = Frustum::fromViewProjection(s.view_proj);
  const glm::vec4 depth_row(-s.view[0][2], -s.view[1][2], -s.view[2][2], -s.view[3][2]);
  const int depth_bits = visibilityDepthBits(kPacks);
  b.items.clear();
  b.depths.clear();
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (uint32_t i = 0; i < s.instances.size(); ++i) {
    const InstanceData& instance = s.instances[i];
    const uint32_t pack = uint32_t(instance.scale_pack.w);
    const glm::vec3 centre(instance.position_phase), scale(instance.scale_pack);
    if (!frustum.intersectsSphere(centre, kPackRadius[pack] * std::max({scale.x, scale.y, scale.z})))
      continue;
    const float depth = glm::dot(depth_row, glm::vec4(centre, 1.0f));
    lo = std::min(lo, depth);
    hi = std::max(hi, depth);
    b.depths.push_back(depth);
    b.items.push_back(uint64_t(pack) << (32 + depth_bits) | i);
  }
  const uint32_t max_key = (1u << depth_bits) - 1;
  const double range = double(hi) - double(lo);
  const float scale = range > 0.0 ? float(double(max_key) / range) : 0.0f;
  for (size_t k = 0; k < b.items.size(); ++k) {
    const float scaled = (b.depths[k] - lo) * scale;
    b.items[k] |= uint64_t(uint32_t(scaled < float(max_key) ? scaled : float(max_key))) << 32;
  }
}

// The library's gather (prefetching ahead), ordinary stores.
void gather(const Scene& s, const std::vector<uint64_t>& sorted, VisibleSet& visible) {
  visible.instances.resize(sorted.size());
  const uint32_t total = uint32_t(sorted.size());
  for (uint32_t i = 0; i < total; ++i) {
    if (i + 16 < total) {
      const char* ahead = reinterpret_cast<const char*>(&s.instances[uint32_t(sorted[i + 16])]);
      __builtin_prefetch(ahead);
      __builtin_prefetch(ahead + sizeof(InstanceData) - 1);
    }
    visible.instances[i] = s.instances[uint32_t(sorted[i])];
  }
}

void cullAndStdSort(const Scene& s, Baseline& b) {
  cullAndKeys(s, b);
  b.unsorted = b.items;
  std::sort(b.items.begin(), b.items.end());
  gather(s, b.items, b.visible);
  const int depth_bits = visibilityDepthBits(kPacks);
  b.visible.pack_offsets.assign(kPacks + 1, 0);
  for (uint64_t item : b.items) ++b.visible.pack_offsets[(item >> (32 + depth_bits)) + 1];
  for (uint32_t p = 0; p < kPacks; ++p) b.visible.pack_offsets[p + 1] += b.visible.pack_offsets[p];
}

void BM_CullAndStdSort(benchmark::State& state) {
  const Scene& s = scene();
  VisibleSet visible;
  VisibilityScratch scratch;
  scratch.use_std_sort = true;
  for (auto _ : state) {
    cullAndSortFrontToBack(s.instances, kPackRadius, s.view, s.view_proj, visible, scratch, 1);
    benchmark::DoNotOptimize(visible.instances.data());
  }
  state.counters["visible"] = double(visible.instances.size());
  state.SetItemsProcessed(state.iterations() * kInstances);
}
BENCHMARK(BM_CullAndStdSort)->Unit(benchmark::kMillisecond)->UseRealTime();

// std::sort alone on the visible instances' items, in the order the cull leaves them.
void BM_StdSortOnly(benchmark::State& state) {
  const Scene& s = scene();
  Baseline b;
  cullAndKeys(s, b);
  const std::vector<uint64_t> unsorted = b.items;
  std::vector<uint64_t> work;
  for (auto _ : state) {
    state.PauseTiming();
    work = unsorted;
    state.ResumeTiming();
    std::sort(work.begin(), work.end());
    benchmark::DoNotOptimize(work.data());
  }
  state.counters["items"] = double(unsorted.size());
}
BENCHMARK(BM_StdSortOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// The gather alone (one thread), from the sorted order: the random 48-byte reads of the
// instances and the 11 MB of writes, whichever sort produced the order.
void BM_GatherOnly(benchmark::State& state) {
  const Scene& s = scene();
  Baseline b;
  cullAndStdSort(s, b);
  for (auto _ : state) {
    gather(s, b.items, b.visible);
    benchmark::DoNotOptimize(b.visible.instances.data());
  }
}
BENCHMARK(BM_GatherOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// The cull and keys alone (one thread), to separate the sorts from what surrounds them.
void BM_CullAndKeysOnly(benchmark::State& state) {
  const Scene& s = scene();
  Baseline b;
  cullAndKeys(s, b);
  for (auto _ : state) {
    cullAndKeys(s, b);
    benchmark::DoNotOptimize(b.items.data());
  }
}
BENCHMARK(BM_CullAndKeysOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// Both sides measured interleaved in one benchmark, so that the ratio is taken under the same
// machine load: each counter is the median of kRounds wall-clock timings (ms). The radix sort is
// fused with the cull and the gather, so its sort-only time is derived: radix total minus what
// surrounds the sort, which is std_sort_ms - std_sort_only_ms (the same code on both sides).
double medianMs(std::vector<double> v) { return median(std::move(v)) * 1e3; }

void BM_Summary(benchmark::State& state) {
  const Scene& s = scene();
  constexpr int kRounds = 31;
  VisibleSet visible;
  VisibilityScratch scratch1, scratch2, scratch_std;
  scratch_std.use_std_sort = true;
  Baseline b;
  std::vector<double> radix1, radix2, std_sort, std_only, gather_only, order1, order2, std_order;
  std::vector<uint32_t> order(s.instances.size());
  uint32_t offsets[kPacks + 1];
  auto time = [](std::vector<double>& into, auto&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    into.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  auto run = [&](VisibilityScratch& scratch, unsigned threads) {
    cullAndSortFrontToBack(s.instances, kPackRadius, s.view, s.view_proj, visible, scratch, threads);
  };
  auto runOrder = [&](VisibilityScratch& scratch, unsigned threads) {
    cullAndSortDrawOrder(s.instances, kPackRadius, s.view, s.view_proj, order, offsets, scratch, threads);
  };
  cullAndStdSort(s, b);
  runOrder(scratch1, 1);
  runOrder(scratch2, 2);
  runOrder(scratch_std, 1);
  run(scratch1, 1);
  run(scratch2, 2);
  run(scratch_std, 1);
  for (auto _ : state) {
    for (int round = 0; round < kRounds; ++round) {
      time(radix1, [&] { run(scratch1, 1); });
      time(radix2, [&] { run(scratch2, 2); });
      time(std_sort, [&] { run(scratch_std, 1); });
      time(gather_only, [&] { gather(s, b.items, b.visible); });
      std::vector<uint64_t> work = b.unsorted;
      time(std_only, [&] { std::sort(work.begin(), work.end()); });
      time(order1, [&] { runOrder(scratch1, 1); });
      time(order2, [&] { runOrder(scratch2, 2); });
      time(std_order, [&] { runOrder(scratch_std, 1); });
    }
  }
  const double r1 = medianMs(radix1), r2 = medianMs(radix2), st = medianMs(std_sort);
  const double g = medianMs(gather_only), so = medianMs(std_only);
  const double radix_only = r1 - (st - so);
  state.counters["radix_1t_ms"] = r1;
  state.counters["radix_2t_ms"] = r2;
  state.counters["std_sort_ms"] = st;
  state.counters["gather_1t_ms"] = g;
  state.counters["ratio_1t"] = st / r1;
  state.counters["ratio_2t"] = st / r2;
  state.counters["std_sort_only_ms"] = so;
  state.counters["radix_sort_only_1t_ms"] = radix_only;
  state.counters["sort_only_ratio_1t"] = so / radix_only;
  // Draw-order mode: cull + sort to indices, no gather; against std::sort in the same mode.
  const double o1 = medianMs(order1), o2 = medianMs(order2), sto = medianMs(std_order);
  state.counters["order_1t_ms"] = o1;
  state.counters["order_2t_ms"] = o2;
  state.counters["std_sort_order_ms"] = sto;
  state.counters["order_ratio_1t"] = sto / o1;
  state.counters["order_ratio_2t"] = sto / o2;
}
BENCHMARK(BM_Summary)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace boxcast
