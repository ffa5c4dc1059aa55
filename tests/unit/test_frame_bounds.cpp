// The part of an animated pack's box each frame holds (core/frame_bounds.h) and its encoding in
// InstanceData::pose.w (shaders/shared/animation.h): every filtered sample the search can find
// inside a frame's tile lies within that frame's bounds, the bounds are as tight as their rule
// says, and the encoded word holds them, rounded outwards by at most a step.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "animation.h"
#include "baker/animation_atlas.h"
#include "core/frame_bounds.h"
#include "cpu_layer_texture.h"
#include "raycast.h"

namespace boxcast {
namespace {

constexpr int kTile = 12;

// A frame of kTile texels: pair 0 covered over [x0, x1] x [y0, y1] between depths from
// depth_lo to depth_hi, pair 1 over its left half a little deeper; the empty texels beside a
// covered one mirror its interval (as dilateEmptyPairs does), the others hold (1, 0).
PlanarLayers frameTile(int x0, int x1, int y0, int y1, float depth_lo, float depth_hi, std::mt19937& rng) {
  PlanarLayers t;
  t.axis = 0;
  t.resolution = kTile;
  t.layer_count = 4;
  t.depth.assign(t.texelCount() * 4, 0.0f);
  t.normal.assign(t.texelCount() * 4, glm::vec3(0.0f));
  std::uniform_real_distribution<float> depth(depth_lo, depth_hi);
  for (int j = 0; j < kTile; ++j)
    for (int i = 0; i < kTile; ++i)
      for (int k = 0; k < 2; ++k) {
        const int right = k == 0 ? x1 : (x0 + x1) / 2;
        const bool covered = i >= x0 && i <= right && j >= y0 && j <= y1;
        const bool beside = i >= x0 - 1 && i <= right + 1 && j >= y0 - 1 && j <= y1 + 1;
        float e = depth(rng), x = depth(rng);
        if (e > x) std::swap(e, x);
        if (k == 1) e = x, x = std::min(x + 0.05f, depth_hi);
        const size_t at = t.index(i, j, 2 * k);
        t.depth[at] = covered ? e : beside ? x : 1.0f;
        t.depth[at + 1] = covered ? x : beside ? e : 0.0f;
      }
  return t;
}

TEST(FrameBounds, EveryInsideSampleOfAFrameLiesInItsBounds) {
  std::mt19937 rng(7);
  const std::vector<PlanarLayers> frames = {frameTile(2, 6, 3, 9, 0.30f, 0.55f, rng), frameTile(5, 10, 0, 4, 0.10f, 0.90f, rng),
                                            frameTile(0, 11, 6, 11, 0.62f, 0.70f, rng)};
  std::vector<const PlanarLayers*> tiles;
  for (const PlanarLayers& f : frames) tiles.push_back(&f);
  const TileGrid grid = tileGridFor(int(frames.size()), kTile);
  const PlanarLayers atlas = packAtlas(tiles, grid);
  const std::vector<FrameBounds> bounds = planarFrameBounds(atlas, grid, int(frames.size()));
  ASSERT_EQ(bounds.size(), frames.size());

  // Axis x: box x is the depth, box y and z the tile's u and v. Frame 0's covered texels are
  // 2..6 across and 3..9 down, its depths in [0.30, 0.55]: bounds a texel and a half around the
  // centres, the depth exactly its least entry and greatest exit (the mirrored texels' too).
  float entry_min = 1.0f, exit_max = 0.0f;
  for (size_t t = 0; t < frames[0].depth.size(); t += 2)
    if (frames[0].depth[t] != 1.0f || frames[0].depth[t + 1] != 0.0f)
      entry_min = std::min(entry_min, frames[0].depth[t]), exit_max = std::max(exit_max, frames[0].depth[t + 1]);
  EXPECT_FLOAT_EQ(bounds[0].lo.x, entry_min);
  EXPECT_FLOAT_EQ(bounds[0].hi.x, exit_max);
  EXPECT_FLOAT_EQ(bounds[0].lo.y, (2.0f + 0.5f - 1.5f) / kTile);
  EXPECT_FLOAT_EQ(bounds[0].hi.y, (6.0f + 0.5f + 1.5f) / kTile);
  EXPECT_FLOAT_EQ(bounds[0].lo.z, (3.0f + 0.5f - 1.5f) / kTile);
  EXPECT_FLOAT_EQ(bounds[0].hi.z, (9.0f + 0.5f + 1.5f) / kTile);
  EXPECT_FLOAT_EQ(bounds[2].hi.y, 1.0f);  // clamped to the box

  // The search's own sampling (the GPU's rules, raycast.h): random points over each frame's tile.
  std::vector<glm::vec4> texels(atlas.texelCount());
  for (size_t i = 0; i < texels.size(); ++i)
    texels[i] = glm::vec4(atlas.depth[4 * i], atlas.depth[4 * i + 1], atlas.depth[4 * i + 2], atlas.depth[4 * i + 3]);
  shader::LayerTexture tex;
  tex.width = tex.height = atlas.resolution;
  tex.texels = texels.data();
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (size_t f = 0; f < frames.size(); ++f) {
    int inside = 0;
    for (int n = 0; n < 200000; ++n) {
      const glm::vec3 s(unit(rng), unit(rng), unit(rng));  // layer space
      const glm::vec4 layers = shader::sampleLayers(
          tex, shader::animationAtlasUv(int(f), glm::vec2(s), grid.columns, float(grid.tile_resolution), float(grid.gutter)));
      if (!shader::insideLayerPairs(layers, s.z)) continue;
      ++inside;
      const glm::vec3 box = shader::fromLayerSpace(s, 0);
      ASSERT_TRUE(glm::all(glm::greaterThanEqual(box, bounds[f].lo)) && glm::all(glm::lessThanEqual(box, bounds[f].hi)))
          << "frame " << f << " at " << box.x << ", " << box.y << ", " << box.z;
    }
    EXPECT_GT(inside, 1000) << f;  // the test sees the frames' insides
  }
}

TEST(FrameBounds, ThePoseWordHoldsTheBoundsRoundedOutwardsByAtMostAStep) {
  const glm::vec3 lo(0.3651f, 0.0f, 0.5f), hi(0.6402f, 1.0f, 0.53125f);
  const glm::uvec4 pose(0u, 0u, 0u, shader::animationPoseBoundsWord(lo, hi));
  glm::vec3 got_lo, got_hi;
  shader::animationPoseBounds(pose, got_lo, got_hi);
  const float step = 1.0f / float(shader::kPoseBoundSteps), margin = shader::kPoseBoundMargin;
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(got_lo[k], lo[k] - margin + 1e-6f) << k;
    EXPECT_GE(got_lo[k], lo[k] - step - margin) << k;
    EXPECT_GE(got_hi[k], hi[k] + margin - 1e-6f) << k;
    EXPECT_LE(got_hi[k], hi[k] + step + margin) << k;
  }
  // 0: the whole box (a still pack's instances).
  shader::animationPoseBounds(glm::uvec4(0u), got_lo, got_hi);
  EXPECT_LE(got_lo.x, 0.0f);
  EXPECT_GE(got_hi.z, 1.0f);
  // Frames that hold nothing: an empty part.
  shader::animationPoseBounds(glm::uvec4(0u, 0u, 0u, shader::animationPoseBoundsWord(glm::vec3(1.0f), glm::vec3(0.0f))),
                              got_lo, got_hi);
  EXPECT_GT(got_lo.x, got_hi.x);
}

}  // namespace
}  // namespace boxcast
