// The compute passes' CPU side: the split by screen size (runtime/small_instances.h) and the tiled
// pass's binning (runtime/tiled_instances.h). Shared out over workers, each gives what one worker
// gives, bit for bit; and the bins hold what the shader's walk relies on (each tile's list near to
// far, every entry's pixels within reach of its tile).
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/thread_pool.h"
#include "runtime/small_instances.h"
#include "runtime/tiled_instances.h"
#include "split_mix.h"

namespace boxcast {
namespace {

// Three packs of unlike boxes and spheres, and a crowd of `count` instances in front of the eye,
// spread over them.
struct Crowd {
  std::vector<GpuPack> packs = std::vector<GpuPack>(3);
  std::vector<shader::InstanceData> instances;
  std::vector<uint32_t> order, offsets;
  Camera camera;
};

Crowd makeCrowd(uint32_t count) {
  Crowd c;
  for (size_t p = 0; p < c.packs.size(); ++p) {
    GpuPack& pack = c.packs[p];
    const glm::vec3 box_min(-1.0f, -0.6f - 0.2f * float(p), -0.8f), box_size(2.0f, 1.2f + 0.4f * float(p), 1.6f);
    pack.volume = {box_min + 0.5f * box_size, 0.45f * glm::length(box_size)};
    pack.constants.box_min = glm::vec4(box_min, pack.volume.centre.x);
    pack.constants.box_size = glm::vec4(box_size, pack.volume.centre.y);
  }
  c.camera.eye = glm::vec3(0.0f, 2.0f, 40.0f);
  c.camera.target = glm::vec3(0.0f);
  test::SplitMix64 random{20261224};
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * float(random.unit()); };
  c.offsets.push_back(0);
  for (uint32_t p = 0; p < 3; ++p) {
    for (uint32_t i = 0; i < count / 3; ++i) {
      shader::InstanceData inst{};
      inst.position_phase = glm::vec4(uniform(-20.0f, 20.0f), uniform(-12.0f, 12.0f),
                                      uniform(-30.0f, 20.0f), 0.0f);
      inst.rotation = glm::vec4(glm::normalize(glm::vec4(uniform(-1.0f, 1.0f), uniform(-1.0f, 1.0f),
                                                         uniform(-1.0f, 1.0f), uniform(0.1f, 1.0f))));
      inst.scale_pack = glm::vec4(uniform(0.05f, 0.6f), uniform(0.05f, 0.6f),
                                  uniform(0.05f, 0.6f), float(p));
      c.order.push_back(uint32_t(c.instances.size()));
      c.instances.push_back(inst);
    }
    c.offsets.push_back(uint32_t(c.order.size()));
  }
  return c;
}

TileBins binned(const Crowd& c, unsigned threads) {
  static ThreadPool pool;
  TileBins bins;
  binTiledInstances(c.instances.data(), c.order, c.offsets, c.packs, c.camera, 640, 360, bins, &pool, threads);
  return bins;
}

TEST(TiledBins, SharedOutOverWorkersTheBinsAreOneWorkersBitForBit) {
  const Crowd crowd = makeCrowd(120000);
  const TileBins one = binned(crowd, 1);
  ASSERT_EQ(one.packs.size(), 9u);
  EXPECT_GT(one.entries, crowd.instances.size());
  for (unsigned threads : {2u, 3u, 7u}) {
    const TileBins many = binned(crowd, threads);
    ASSERT_EQ(many.word_count, one.word_count) << threads;
    EXPECT_EQ(many.entries, one.entries) << threads;
    EXPECT_EQ(many.packs, one.packs) << threads;
    EXPECT_EQ(std::memcmp(many.words.data(), one.words.data(), one.word_count * sizeof(uint32_t)), 0) << threads;
  }
  // A second frame into the same bins (warm) gives them again.
  TileBins again = binned(crowd, 2);
  ThreadPool pool;
  binTiledInstances(crowd.instances.data(), crowd.order, crowd.offsets, crowd.packs, crowd.camera, 640, 360, again,
                    &pool, 2);
  ASSERT_EQ(again.word_count, one.word_count);
  EXPECT_EQ(std::memcmp(again.words.data(), one.words.data(), one.word_count * sizeof(uint32_t)), 0);
}

TEST(InstanceSplit, SharedOutOverWorkersTheSplitIsOneWorkersInTheSameOrder) {
  Crowd crowd = makeCrowd(120000);
  crowd.camera.eye = glm::vec3(0.0f, 1.0f, 12.0f);  // some boxes cut by the near plane, some behind
  crowd.camera.near_plane = 0.5f;
  const std::vector<float> radii = {1.5f, 1.6f, 1.7f};
  InstanceSplit one, many;
  splitSmallInstances(crowd.instances.data(), crowd.order.data(), crowd.offsets, radii, crowd.camera, 360, 8.0f,
                      true, one);
  ASSERT_GT(one.smallCount(), 1000u);
  ASSERT_GT(one.tiledCount(), 1000u);
  ASSERT_GT(one.box_order.size(), 100u);
  ThreadPool pool;
  for (unsigned threads : {2u, 3u, 2u}) {
    splitSmallInstances(crowd.instances.data(), crowd.order.data(), crowd.offsets, radii, crowd.camera, 360, 8.0f,
                        true, many, &pool, threads);
    EXPECT_EQ(many.small_order, one.small_order) << threads;
    EXPECT_EQ(many.tiled_order, one.tiled_order) << threads;
    EXPECT_EQ(many.box_order, one.box_order) << threads;
    EXPECT_EQ(many.small_offsets, one.small_offsets) << threads;
    EXPECT_EQ(many.tiled_offsets, one.tiled_offsets) << threads;
    EXPECT_EQ(many.box_offsets, one.box_offsets) << threads;
  }
}

TEST(TiledBins, EachTilesListRunsNearToFarOverEntriesThatReachIt) {
  const Crowd crowd = makeCrowd(30000);
  const TileBins bins = binned(crowd, 2);
  size_t entries = 0;
  for (size_t g = 0; g + 2 < bins.packs.size(); g += 3) {
    const uint32_t* record = bins.words.data() + bins.packs[g + 1];
    for (uint32_t t = 0; t < bins.packs[g + 2]; ++t, record += 3) {
      const uint32_t tile_x = record[0] & 0xffffu, tile_y = record[0] >> 16;
      float previous = INFINITY;
      for (uint32_t w = record[1]; w < record[2]; w += 4, ++entries) {
        const uint32_t* entry = bins.words.data() + w;
        float nearest;
        std::memcpy(&nearest, &entry[1], sizeof(nearest));
        EXPECT_LE(nearest, previous) << "tile " << tile_x << "," << tile_y;  // reversed-Z: nearer is larger
        previous = nearest;
        const uint32_t x0 = entry[2] & 0xffffu, x1 = entry[2] >> 16, y0 = entry[3] & 0xffffu, y1 = entry[3] >> 16;
        EXPECT_LE(x0 / kTilePixels, tile_x);
        EXPECT_GE(x1 / kTilePixels, tile_x);
        EXPECT_LE(y0 / kTilePixels, tile_y);
        EXPECT_GE(y1 / kTilePixels, tile_y);
      }
    }
  }
  EXPECT_EQ(entries, bins.entries);
}

}  // namespace
}  // namespace boxcast
