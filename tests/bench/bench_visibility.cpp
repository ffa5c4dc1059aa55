// Per-frame visibility cost for 250,000 asteroids: the parallel cull + radix sort against the same
// work done with std::sort. The scene is the asteroid ring seen from just outside it: ~92 % of the
// instances stay visible, close to the worst case for the sort and the gather.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bit>
#include <random>
#include <thread>

#include "demo_scenes/asteroid_ring.h"
#include "runtime/camera.h"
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
    return Scene{ring.instances(), camera.view(), camera.projection(16.0f / 9.0f) * camera.view()};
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

// The same key the radix sort uses (pack in the top 2 bits, ordered depth bits below), with the
// instance index in the low word so std::sort orders exactly what the radix sort orders.
uint64_t sortKey(uint32_t pack, float depth, uint32_t index) {
  uint32_t u = std::bit_cast<uint32_t>(depth);
  u = (u & 0x80000000u) ? ~u : (u | 0x80000000u);
  return (uint64_t((pack << 30) | (u >> 2)) << 32) | index;
}

// One thread: cull with the same frustum test, std::sort the keys, gather.
void cullAndStdSort(const Scene& s, std::vector<uint64_t>& keys, VisibleSet& visible) {
  const Frustum frustum = Frustum::fromViewProjection(s.view_proj);
  const glm::vec4 depth_row(-s.view[0][2], -s.view[1][2], -s.view[2][2], -s.view[3][2]);
  keys.clear();
  for (uint32_t i = 0; i < s.instances.size(); ++i) {
    const InstanceData& instance = s.instances[i];
    const uint32_t pack = uint32_t(instance.scale_pack.w);
    const glm::vec3 centre(instance.position_phase), scale(instance.scale_pack);
    if (!frustum.intersectsSphere(centre, kPackRadius[pack] * std::max({scale.x, scale.y, scale.z})))
      continue;
    keys.push_back(sortKey(pack, glm::dot(depth_row, glm::vec4(centre, 1.0f)), i));
  }
  std::sort(keys.begin(), keys.end());
  visible.instances.resize(keys.size());
  visible.pack_offsets.assign(kPacks + 1, 0);
  for (size_t i = 0; i < keys.size(); ++i) {
    visible.instances[i] = s.instances[uint32_t(keys[i])];
    ++visible.pack_offsets[(keys[i] >> 62) + 1];
  }
  for (uint32_t p = 0; p < kPacks; ++p) visible.pack_offsets[p + 1] += visible.pack_offsets[p];
}

void BM_CullAndStdSort(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<uint64_t> keys;
  VisibleSet visible;
  cullAndStdSort(s, keys, visible);
  for (auto _ : state) {
    cullAndStdSort(s, keys, visible);
    benchmark::DoNotOptimize(visible.instances.data());
  }
  state.counters["visible"] = double(visible.instances.size());
  state.SetItemsProcessed(state.iterations() * kInstances);
}
BENCHMARK(BM_CullAndStdSort)->Unit(benchmark::kMillisecond)->UseRealTime();

// std::sort alone on the visible instances' keys, shuffled (the ring's instance order is random in
// depth anyway); the copy into the work buffer is timed too, it is ~1 % of the sort.
void BM_StdSortKeysOnly(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<uint64_t> sorted;
  VisibleSet visible;
  cullAndStdSort(s, sorted, visible);
  std::vector<uint64_t> unsorted = sorted, work;
  std::mt19937_64 rng(1);
  std::shuffle(unsorted.begin(), unsorted.end(), rng);
  for (auto _ : state) {
    work = unsorted;
    std::sort(work.begin(), work.end());
    benchmark::DoNotOptimize(work.data());
  }
  state.counters["keys"] = double(unsorted.size());
}
BENCHMARK(BM_StdSortKeysOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace boxcast
