// Frustum culling and front-to-back sorting, checked against analytic frusta and std::sort.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/camera.h"
#include "runtime/visibility.h"

// Counts heap allocations while a test asks for it, to check that a warm frame allocates nothing.
// Replacing the global operators is binary-wide; outside the counted window they only forward to
// malloc/free (delete is replaced too so sanitizers see matching pairs).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

// GCC flags free() on memory from operator new once it inlines these; here both sides are ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace boxcast {
namespace {

// An instance whose phase carries its index, so a test can tell which ones survived.
InstanceData makeInstance(glm::vec3 position, float scale, uint32_t pack, uint32_t id) {
  InstanceData instance{};
  instance.position_phase = glm::vec4(position, float(id));
  instance.rotation = glm::vec4(0, 0, 0, 1);
  instance.scale_pack = glm::vec4(glm::vec3(scale), float(pack));
  return instance;
}

uint32_t idOf(const InstanceData& instance) { return uint32_t(instance.position_phase.w); }

struct View {
  Camera camera;
  float aspect = 1.5f;
  glm::mat4 view() const { return camera.view(); }
  glm::mat4 viewProj() const { return camera.projection(aspect) * camera.view(); }
  float depthOf(const InstanceData& i) const {
    return -(view() * glm::vec4(glm::vec3(i.position_phase), 1.0f)).z;
  }
};

// The frustum from the camera's geometry, not from a matrix: in view space the side planes pass
// through the eye at the half-angles, the near plane is z = -near. Returns the smallest signed
// margin (distance of the centre to a plane plus the radius); the sphere meets every half-space
// when it is >= 0.
float analyticMargin(const View& v, glm::vec3 world_centre, float radius) {
  const glm::vec3 c = glm::vec3(v.view() * glm::vec4(world_centre, 1.0f));
  const float half_y = glm::radians(v.camera.fov_y_degrees) * 0.5f;
  const float half_x = std::atan(std::tan(half_y) * v.aspect);
  const glm::vec3 normals[4] = {{std::cos(half_x), 0, -std::sin(half_x)},
                                {-std::cos(half_x), 0, -std::sin(half_x)},
                                {0, std::cos(half_y), -std::sin(half_y)},
                                {0, -std::cos(half_y), -std::sin(half_y)}};
  float margin = -c.z - v.camera.near_plane + radius;
  for (const glm::vec3& n : normals) margin = std::min(margin, glm::dot(n, c) + radius);
  return margin;
}

std::set<uint32_t> keptIds(const VisibleSet& set) {
  std::set<uint32_t> ids;
  for (const InstanceData& i : set.instances) ids.insert(idOf(i));
  return ids;
}

// The key quantises depth linearly over the visible range into visibilityDepthBits(pack_count)
// bits, so the order is exact to one quantum, (max - min) / (2^bits - 1). The slack on top covers
// float rounding: of the scaled depth in the key (~2^-24 of 2^bits quanta, so < 0.1 quantum) and of
// this test's depth, computed as view * p rather than with the cull's dot product.
float depthQuantum(float near, float far, uint32_t pack_count) {
  return (far - near) / float((1u << visibilityDepthBits(pack_count)) - 1);
}
bool sameDepth(float a, float b, float quantum) {
  return std::abs(a - b) <= 1.25f * quantum + 1e-6f * std::max(std::abs(a), 1e-3f);
}

// Every group holds exactly its pack's instances, near to far; the groups' depth sequences equal
// std::sort's up to the key's depth quantum; the ids are a permutation of `expected_ids`.
void expectSortedAndGrouped(const View& v, const VisibleSet& set, std::span<const InstanceData> input,
                            const std::set<uint32_t>& expected_ids, uint32_t pack_count) {
  ASSERT_EQ(set.pack_offsets.size(), pack_count + 1);
  ASSERT_EQ(set.pack_offsets.front(), 0u);
  ASSERT_EQ(set.pack_offsets.back(), set.instances.size());
  ASSERT_EQ(set.instances.size(), expected_ids.size());
  EXPECT_EQ(keptIds(set), expected_ids);
  float near = std::numeric_limits<float>::infinity(), far = -near;
  for (uint32_t id : expected_ids) {
    near = std::min(near, v.depthOf(input[id]));
    far = std::max(far, v.depthOf(input[id]));
  }
  const float quantum = expected_ids.empty() ? 0.0f : depthQuantum(near, far, pack_count);
  for (uint32_t p = 0; p < pack_count; ++p) {
    std::vector<float> expected;
    for (uint32_t id : expected_ids) {
      if (uint32_t(input[id].scale_pack.w) == p) expected.push_back(v.depthOf(input[id]));
    }
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(set.pack_offsets[p + 1] - set.pack_offsets[p], expected.size()) << "pack " << p;
    for (uint32_t i = set.pack_offsets[p]; i < set.pack_offsets[p + 1]; ++i) {
      const InstanceData& instance = set.instances[i];
      ASSERT_EQ(uint32_t(instance.scale_pack.w), p) << "at " << i;
      ASSERT_TRUE(sameDepth(v.depthOf(instance), expected[i - set.pack_offsets[p]], quantum))
          << "at " << i << ": " << v.depthOf(instance) << " vs " << expected[i - set.pack_offsets[p]]
          << ", quantum " << quantum;
    }
  }
}

// Random instances inside a cone well within the frustum, spread over `pack_count` packs.
std::vector<InstanceData> instancesAhead(const View& v, uint32_t count, uint32_t pack_count,
                                         uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> depth(1.0f, 200.0f), side(-0.3f, 0.3f);
  const glm::mat4 to_world = glm::inverse(v.view());
  std::vector<InstanceData> instances;
  for (uint32_t i = 0; i < count; ++i) {
    const float d = depth(rng);
    const glm::vec3 world = glm::vec3(to_world * glm::vec4(side(rng) * d, side(rng) * d, -d, 1));
    instances.push_back(makeInstance(world, 0.5f, rng() % pack_count, i));
  }
  return instances;
}

View simpleView() {
  View v;
  v.camera.eye = glm::vec3(0.0f);
  v.camera.target = glm::vec3(0, 0, -1);
  v.camera.fov_y_degrees = 60.0f;
  v.camera.near_plane = 0.1f;
  v.aspect = 1.0f;
  return v;
}

TEST(Frustum, ReversedInfiniteProjectionGivesFiveUnitPlanes) {
  const View v = simpleView();
  const Frustum frustum = Frustum::fromViewProjection(v.viewProj());
  EXPECT_EQ(frustum.plane_count, 5);  // the far plane at infinity is dropped
  for (int i = 0; i < frustum.plane_count; ++i) {
    EXPECT_NEAR(glm::length(glm::vec3(frustum.planes[i])), 1.0f, 1e-5f);
  }
  EXPECT_TRUE(frustum.intersectsSphere({0, 0, -1e7f}, 0.0f));  // no far plane
  EXPECT_FALSE(frustum.intersectsSphere({0, 0, -0.05f}, 0.01f));  // before the near plane
  EXPECT_TRUE(frustum.intersectsSphere({0, 0, -0.05f}, 0.06f));
}

TEST(Frustum, ConventionalProjectionKeepsItsFarPlane) {
  const glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(60.0f), 1.0f, 0.1f, 100.0f);
  const Frustum frustum = Frustum::fromViewProjection(proj);
  EXPECT_EQ(frustum.plane_count, 6);
  EXPECT_TRUE(frustum.intersectsSphere({0, 0, -99}, 0.0f));
  EXPECT_FALSE(frustum.intersectsSphere({0, 0, -101}, 0.5f));
}

TEST(Visibility, SimpleCameraKeepsExactlyTheSpheresInView) {
  const View v = simpleView();
  const float right_edge_x = 10.0f * std::tan(glm::radians(30.0f));  // at depth 10
  const float to_plane = std::cos(glm::radians(30.0f));  // distance per unit of x past the edge
  const std::vector<InstanceData> instances = {
      makeInstance({0, 0, -10}, 1.0f, 0, 0),                                // ahead: kept
      makeInstance({0, 0, 10}, 1.0f, 0, 1),                                 // behind: dropped
      makeInstance({100, 0, -10}, 1.0f, 0, 2),                              // far side: dropped
      makeInstance({right_edge_x + 0.5f / to_plane, 0, -10}, 1.0f, 0, 3),   // straddles: kept
      makeInstance({right_edge_x + 1.5f / to_plane, 0, -10}, 1.0f, 0, 4),   // just out: dropped
      makeInstance({0, 0, 0.2f}, 0.5f, 0, 5),     // behind the eye, reaching past near: kept
      makeInstance({0, 0, -1e6f}, 1.0f, 0, 6),    // very far (infinite far plane): kept
      makeInstance({0, 30, -10}, 1.0f, 0, 7),     // above: dropped
      makeInstance({0, 0, -0.03f}, 0.02f, 0, 9),  // inside the side planes, before near: dropped
  };
  const float pack_radius[] = {1.0f};
  VisibleSet set;
  VisibilityScratch scratch;
  cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch, 1);
  ASSERT_EQ(set.instances.size(), 4u);
  // Near to far, the sphere centred behind the eye first.
  EXPECT_EQ(idOf(set.instances[0]), 5u);
  EXPECT_EQ(idOf(set.instances[3]), 6u);
  EXPECT_EQ(keptIds(set), (std::set<uint32_t>{0, 3, 5, 6}));
  EXPECT_EQ(set.pack_offsets, (std::vector<uint32_t>{0, 4}));
}

TEST(Visibility, CullingMatchesAnalyticFrustumForRandomCameras) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-40.0f, 40.0f), size(0.05f, 3.0f);
  for (int trial = 0; trial < 5; ++trial) {
    View v;
    v.camera.eye = {coord(rng), coord(rng), coord(rng)};
    v.camera.target = {coord(rng), coord(rng), coord(rng)};
    v.camera.fov_y_degrees = 30.0f + 15.0f * trial;
    v.camera.near_plane = 0.05f;
    v.aspect = 0.75f + 0.25f * trial;
    std::vector<InstanceData> instances;
    std::set<uint32_t> expected;
    const float pack_radius[] = {1.0f, 2.0f};
    for (uint32_t i = 0; instances.size() < 40000; ++i) {
      const glm::vec3 centre(coord(rng), coord(rng), coord(rng));
      const uint32_t pack = i % 2;
      const float scale = size(rng);
      const float margin = analyticMargin(v, centre, pack_radius[pack] * scale);
      if (std::abs(margin) < 1e-3f) continue;  // too close to call in float
      if (margin > 0) expected.insert(uint32_t(instances.size()));
      instances.push_back(makeInstance(centre, scale, pack, uint32_t(instances.size())));
    }
    VisibleSet set;
    VisibilityScratch scratch;
    cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch, 2);
    ASSERT_GT(expected.size(), 100u);
    EXPECT_EQ(keptIds(set), expected) << "trial " << trial;
    expectSortedAndGrouped(v, set, instances, expected, 2);
  }
}

TEST(Visibility, SortEqualsStdSortForEveryThreadCount) {
  View v;
  v.camera.eye = {3, 4, 5};
  v.camera.target = {-10, 0, -30};
  for (uint32_t count : {1u, 1000u, 100000u}) {
    const std::vector<InstanceData> instances = instancesAhead(v, count, 3, count);
    std::set<uint32_t> all;
    for (uint32_t i = 0; i < count; ++i) all.insert(i);
    const float pack_radius[] = {1.0f, 1.0f, 1.0f};
    VisibleSet reference;
    for (unsigned threads : {1u, 2u, 3u, 0u}) {
      VisibleSet set;
      VisibilityScratch scratch;
      cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch,
                             threads);
      SCOPED_TRACE(testing::Message() << count << " instances, " << threads << " threads");
      expectSortedAndGrouped(v, set, instances, all, 3);
      // The LSD sort is stable, so the order does not depend on how the work was split.
      if (threads == 1) reference = set;
      ASSERT_EQ(set.instances.size(), reference.instances.size());
      for (size_t i = 0; i < set.instances.size(); ++i) {
        ASSERT_EQ(idOf(set.instances[i]), idOf(reference.instances[i]));
      }
    }
    // The benchmark's std::sort mode sorts the same items, so it gives exactly the same order.
    VisibleSet by_std_sort;
    VisibilityScratch std_scratch;
    std_scratch.use_std_sort = true;
    cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), by_std_sort,
                           std_scratch, 2);
    ASSERT_EQ(by_std_sort.instances.size(), reference.instances.size());
    EXPECT_EQ(by_std_sort.pack_offsets, reference.pack_offsets);
    for (size_t i = 0; i < reference.instances.size(); ++i) {
      ASSERT_EQ(idOf(by_std_sort.instances[i]), idOf(reference.instances[i])) << "at " << i;
    }
  }
}

TEST(Visibility, SortsAQuarterMillionInstances) {
  View v;
  v.camera.eye = {0, 2, 50};
  v.camera.target = {0, 0, 0};
  std::vector<InstanceData> instances = instancesAhead(v, 250000, 3, 42);
  // A quarter of them behind the camera.
  for (size_t i = 0; i < instances.size(); i += 4) instances[i].position_phase.z = 200.0f;
  std::set<uint32_t> expected;
  for (uint32_t i = 0; i < instances.size(); ++i) {
    if (i % 4 != 0) expected.insert(i);
  }
  const float pack_radius[] = {1.0f, 1.0f, 1.0f};
  VisibleSet set;
  VisibilityScratch scratch;
  cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch);
  expectSortedAndGrouped(v, set, instances, expected, 3);
}

// Past 1024 packs the key no longer fits two digits and the sort takes three passes.
TEST(Visibility, ManyPacksTakeThreePasses) {
  View v;
  v.camera.eye = {3, 4, 5};
  v.camera.target = {-10, 0, -30};
  constexpr uint32_t kManyPacks = 1500;
  EXPECT_GT(std::bit_width(kManyPacks - 1) + visibilityDepthBits(kManyPacks), 22);
  const std::vector<InstanceData> instances = instancesAhead(v, 50000, kManyPacks, 3);
  std::set<uint32_t> all;
  for (uint32_t i = 0; i < instances.size(); ++i) all.insert(i);
  const std::vector<float> pack_radius(kManyPacks, 1.0f);
  for (unsigned threads : {1u, 2u, 3u}) {
    VisibleSet set;
    VisibilityScratch scratch;
    cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch, threads);
    SCOPED_TRACE(testing::Message() << threads << " threads");
    expectSortedAndGrouped(v, set, instances, all, kManyPacks);
  }
}

// The draw order is the index sequence of what cullAndSortFrontToBack gathers: for few packs (the
// last radix pass writes the indices), many packs (three passes, indices read off the sorted
// items) and the std::sort mode, on any thread count.
TEST(Visibility, DrawOrderIndexesWhatTheVisibleSetHolds) {
  View v;
  v.camera.eye = {0, 2, 50};
  v.camera.target = {0, 0, 0};
  for (uint32_t pack_count : {1u, 3u, 1500u}) {
    std::vector<InstanceData> instances = instancesAhead(v, 70001, pack_count, pack_count);
    for (size_t i = 0; i < instances.size(); i += 3) instances[i].position_phase.z = 200.0f;  // culled
    const std::vector<float> pack_radius(pack_count, 1.0f);
    for (unsigned threads : {1u, 2u, 3u}) {
      for (bool std_sort : {false, true}) {
        VisibleSet set;
        VisibilityScratch scratch;
        scratch.use_std_sort = std_sort;
        cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch, threads);
        std::vector<uint32_t> order(instances.size(), 0xFFFFFFFFu), offsets(pack_count + 1, 99);
        // Twice: a warm scratch must give the same answer as a cold one.
        for (int round = 0; round < 2; ++round) {
          const uint32_t count = cullAndSortDrawOrder(instances, pack_radius, v.view(), v.viewProj(), order,
                                                      offsets, scratch, threads);
          SCOPED_TRACE(testing::Message() << pack_count << " packs, " << threads << " threads, std::sort "
                                          << std_sort << ", round " << round);
          ASSERT_EQ(count, set.instances.size());
          ASSERT_GT(count, 0u);
          EXPECT_EQ(offsets, set.pack_offsets);
          for (uint32_t i = 0; i < count; ++i) {
            ASSERT_LT(order[i], instances.size()) << "at " << i;
            ASSERT_EQ(std::memcmp(&instances[order[i]], &set.instances[i], sizeof(InstanceData)), 0) << "at " << i;
          }
        }
      }
    }
  }
}

TEST(Visibility, WarmFrameAllocatesNothing) {
  View v;
  const std::vector<InstanceData> instances = instancesAhead(v, 120000, 3, 5);
  const float pack_radius[] = {1.0f, 1.0f, 1.0f};
  VisibleSet set;
  VisibilityScratch scratch;
  // Views that cull and order differently; the first round grows the scratch and the workers.
  auto frames = [&] {
    for (int frame = 0; frame < 3; ++frame) {
      View moved = v;
      moved.camera.eye.x += 0.5f * frame;
      cullAndSortFrontToBack(instances, pack_radius, moved.view(), moved.viewProj(), set, scratch,
                             4);
    }
  };
  frames();
  g_allocations = 0;
  g_count_allocations = true;
  frames();
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(Visibility, EmptyInputAndNoPacks) {
  const View v = simpleView();
  VisibleSet set;
  VisibilityScratch scratch;
  const float pack_radius[] = {1.0f, 1.0f};
  cullAndSortFrontToBack({}, pack_radius, v.view(), v.viewProj(), set, scratch);
  EXPECT_TRUE(set.instances.empty());
  EXPECT_EQ(set.pack_offsets, (std::vector<uint32_t>{0, 0, 0}));
  // An instance without packs to draw it with is the caller's mistake (below), not a cull.
  const std::vector<InstanceData> one = {makeInstance({0, 0, -5}, 1.0f, 0, 0)};
  EXPECT_THROW(cullAndSortFrontToBack(one, {}, v.view(), v.viewProj(), set, scratch), std::invalid_argument);
}

// boxcast_visibility_portable_tests runs this file against the build without SSE (what arm64
// builds): it must really be that path.
TEST(Visibility, BuildRunsTheExpectedPath) {
#if defined(BOXCAST_NO_SIMD) || !defined(__SSE2__)
  EXPECT_FALSE(visibilityUsesSimd());
#else
  EXPECT_TRUE(visibilityUsesSimd());
#endif
}

// An instance naming a pack that does not exist, or with a scale that is not positive (a mirror
// flips the box's winding, and every pass culls faces by winding), is refused with its index,
// never silently dropped; in the four-wide loop and in the scalar tail alike.
TEST(Visibility, UndrawableInstancesAreRefusedNamingThem) {
  const View v = simpleView();
  const float pack_radius[] = {1.0f, 1.0f};
  const struct {
    const char* what;
    float pack;
    glm::vec3 scale;
  } cases[] = {{"pack 3", 3.0f, glm::vec3(1.0f)},
               {"pack -1", -1.0f, glm::vec3(1.0f)},
               {"pack nan", NAN, glm::vec3(1.0f)},
               {"scale (-1.0", 0.0f, glm::vec3(-1.0f, 1.0f, 1.0f)},
               {"scale (1.000000, 0.0", 1.0f, glm::vec3(1.0f, 0.0f, 1.0f)},
               {"must be positive", 1.0f, glm::vec3(1.0f, 1.0f, NAN)}};
  for (const auto& c : cases)
    for (uint32_t at : {1u, 9u}) {  // lanes 0..7 go four at a time, 8 and 9 through the tail
      SCOPED_TRACE(std::string(c.what) + " at " + std::to_string(at));
      std::vector<InstanceData> instances;
      for (uint32_t i = 0; i < 10; ++i) instances.push_back(makeInstance({0, 0, -5.0f - float(i)}, 1.0f, i % 2, i));
      instances[at].scale_pack = glm::vec4(c.scale, c.pack);
      for (unsigned threads : {1u, 2u}) {
        VisibleSet set;
        VisibilityScratch scratch;
        try {
          cullAndSortFrontToBack(instances, pack_radius, v.view(), v.viewProj(), set, scratch, threads);
          ADD_FAILURE() << "not refused";
        } catch (const std::invalid_argument& e) {
          const std::string message = e.what();
          EXPECT_NE(message.find("instance " + std::to_string(at) + " "), std::string::npos) << message;
          EXPECT_NE(message.find(c.what), std::string::npos) << message;
        }
      }
    }
}

}  // namespace
}  // namespace boxcast
