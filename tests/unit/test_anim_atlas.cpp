// Animation: drift-free frame selection, atlas uv mapping with gutters, periodic deformations,
// frame patterns, and depth-aware mips.
#include <cmath>

#include <gtest/gtest.h>

#include "baker/animation_atlas.h"
#include "baker/deform.h"
#include "baker/mesh_sequence.h"
#include "core/input_error.h"
#include "core/layer_mips.h"
#include "demo_scenes/shapes.h"
#include "scene/camera.h"
#include "shaders/shared/animation.h"
#include "shaders/shared/cpu_layer_texture.h"

namespace boxcast {
namespace {

TEST(AnimationAtlas, TileUvsMapInsideTheirTileAndGuttersReplicateEdges) {
  const TileGrid grid = tileGridFor(5, 8, 4);
  EXPECT_EQ(grid.columns, 3);
  EXPECT_EQ(grid.rows, 3);
  std::vector<PlanarLayers> tiles(5);
  for (int f = 0; f < 5; ++f) {
    PlanarLayers& t = tiles[f];
    t.resolution = 8;
    t.layer_count = 4;
    for (size_t k = 0; k < 8 * 8 * 4; ++k) t.depth.push_back(k % 2 == 0 ? 0.1f * f : 0.1f * f + 0.05f);
    t.normal.assign(8 * 8 * 4, glm::vec3(0, 0, 1));
  }
  const PlanarLayers atlas = packAtlas({&tiles[0], &tiles[1], &tiles[2], &tiles[3], &tiles[4]}, grid);
  EXPECT_EQ(atlas.resolution, 3 * 16);
  std::vector<glm::vec4> texels;
  for (size_t t = 0; t < atlas.texelCount(); ++t)
    texels.emplace_back(atlas.depth[4 * t], atlas.depth[4 * t + 1], atlas.depth[4 * t + 2], atlas.depth[4 * t + 3]);
  const shader::LayerTexture tex{atlas.resolution, atlas.resolution, texels.data()};
  for (int f = 0; f < 5; ++f)
    for (float u : {0.0f, 0.01f, 0.5f, 0.99f, 1.0f, 1.5f})
      for (float v : {0.0f, 0.5f, 1.0f}) {
        // Bilinear filtering at any in-tile uv (even the very edge) reads only this frame.
        const glm::vec2 uv = shader::animationAtlasUv(f, {u, v}, grid.columns, 8.0f, 4.0f);
        EXPECT_NEAR(shader::sampleLayers(tex, uv).x, 0.1f * f, 1e-6f) << f << " " << u << " " << v;
      }
  const glm::vec4 t = shader::animationTileTransform(4, 3, 8.0f, 4.0f);  // column 1, row 1
  EXPECT_FLOAT_EQ(t.z, 20.0f / 48.0f);
  EXPECT_FLOAT_EQ(t.x, 8.0f / 48.0f);
}

TEST(Deform, IsPeriodicAndMovesTheMesh) {
  const TriangleMesh rest = makeTorus(1.0f, 0.3f, 32, 16);
  for (Deformation d : {Deformation::kSwim, Deformation::kFlap, Deformation::kWobble}) {
    const TriangleMesh f0 = deformFrame(rest, d, 0, 8), f8 = deformFrame(rest, d, 8, 8), f2 = deformFrame(rest, d, 2, 8);
    EXPECT_EQ(f0.positions, f8.positions);
    float moved = 0.0f;
    for (size_t k = 0; k < rest.positions.size(); ++k) moved = std::max(moved, glm::length(f2.positions[k] - f0.positions[k]));
    EXPECT_GT(moved, 0.05f) << deformationName(d);
    EXPECT_EQ(f2.corner_normals.size(), 3 * f2.triangles.size());
  }
  EXPECT_THROW(deformationFromName("twist"), InputError);
}

TEST(MeshSequence, FormatsOnlyIntegerConversions) {
  EXPECT_EQ(formatFramePath("fish_%03d.obj", 7), "fish_007.obj");
  EXPECT_EQ(formatFramePath("f%d_100%%.obj", 12), "f12_100%.obj");
  EXPECT_THROW(formatFramePath("fish_%s.obj", 1), InputError);
  EXPECT_THROW(formatFramePath("fish.obj", 1), InputError);
  EXPECT_THROW(formatFramePath("a%db%d.obj", 1), InputError);
  EXPECT_THROW(sequenceFrames("/nonexistent/fish_%03d.obj"), InputError);
}

TEST(LayerMips, NeverAverageSurfaceWithEmpty) {
  PlanarLayers child;
  child.resolution = 2;
  child.layer_count = 2;
  // Two covered children (0.2..0.5, 0.3..0.7) and two empty ones (1, 0): parent = (0.2, 0.7).
  child.depth = {0.2f, 0.5f, 1.0f, 0.0f, 0.3f, 0.7f, 1.0f, 0.0f};
  child.normal.assign(8, glm::vec3(0, 0, 1));
  PlanarLayers parent = downsampleLayers(child);
  EXPECT_EQ(parent.depth[0], 0.2f);
  EXPECT_EQ(parent.depth[1], 0.7f);
  // No covered child: the mean of inverted pairs, still inverted.
  child.depth = {0.6f, 0.4f, 1.0f, 0.0f, 0.9f, 0.1f, 1.0f, 0.0f};
  parent = downsampleLayers(child);
  EXPECT_GT(parent.depth[0], parent.depth[1]);
  EXPECT_NEAR(parent.depth[0], 0.875f, 1e-6f);
  EXPECT_EQ(mipLevelCount(256), 9);
  EXPECT_EQ(mipLevelCount(48, 3), 3);
  EXPECT_EQ(mipLevelCount(12), 3);
}

}  // namespace
}  // namespace boxcast
