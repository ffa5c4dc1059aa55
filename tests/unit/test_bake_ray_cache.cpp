// A re-bake that replays the rays of the bake before it (BakeRayCache: the growth's step to more or
// fewer layers at one resolution, bake_pack.cpp) is the bake that casts them: the same layers, loss
// and depth complexity, on a closed mesh and on an open one (the winding number's intervals, caps
// and shells).
#include <gtest/gtest.h>

#include "baker/cube_bake.h"
#include "baker/layer_grid_bake.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {

// A torus seen edge-on holds two intervals per ray, so 2 layers lose surface where 4 do not; with
// every 7th triangle gone it is open, and bakes by the winding number.
TriangleMesh torus(bool open) {
  TriangleMesh mesh = makeTorus(1.0f, 0.35f, 32, 16);
  if (open) {
    std::vector<glm::uvec3> kept;
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      if (t % 7 != 3) kept.push_back(mesh.triangles[t]);
    mesh.triangles = kept;
  }
  computeCornerNormals(mesh);
  return mesh;
}

void expectSameGrid(const PlanarLayers& replayed, const PlanarLayers& cast) {
  EXPECT_EQ(replayed.axis, cast.axis);
  EXPECT_EQ(replayed.layer_count, cast.layer_count);
  EXPECT_TRUE(replayed.depth == cast.depth);
  EXPECT_TRUE(replayed.normal == cast.normal);
  EXPECT_TRUE(replayed.albedo == cast.albedo);
  EXPECT_TRUE(replayed.cap == cast.cap);
}

class BakeRayCacheTest : public ::testing::TestWithParam<bool> {};

TEST_P(BakeRayCacheTest, PlanarReBakeWithMoreLayersReplaysTheRaysAndBakesTheSame) {
  const TriangleMesh mesh = torus(GetParam());
  const BakeMesh bake_mesh(mesh);
  ASSERT_EQ(bake_mesh.shading.boundary_edges > 0, GetParam());
  const Box box = paddedBox(mesh, 48);
  BakeRayCache cache;
  PlanarBakeSettings settings;
  settings.resolution = 48;
  settings.layers = 2;
  settings.axis = 0;  // across the ring: two intervals where a ray passes both sides of the hole
  settings.ray_cache = &cache;
  const PlanarBakeResult fewer = bakePlanarInBox(bake_mesh, settings, box);
  EXPECT_GT(fewer.lost_surface_fraction, 0.01);
  settings.layers = 4;
  const PlanarBakeResult replayed = bakePlanarInBox(bake_mesh, settings, box);
  EXPECT_EQ(cache.replayedBakes(), 1);
  settings.ray_cache = nullptr;
  const PlanarBakeResult cast = bakePlanarInBox(bake_mesh, settings, box);
  expectSameGrid(replayed.layers, cast.layers);
  EXPECT_EQ(replayed.lost_surface_fraction, cast.lost_surface_fraction);
  EXPECT_LT(cast.lost_surface_fraction, fewer.lost_surface_fraction);
  EXPECT_EQ(replayed.max_depth_complexity, cast.max_depth_complexity);
  // Another axis casts other rays: recorded afresh, not replayed.
  settings.ray_cache = &cache;
  settings.axis = 1;
  bakePlanarInBox(bake_mesh, settings, box);
  EXPECT_EQ(cache.replayedBakes(), 1);
}

TEST_P(BakeRayCacheTest, CubeReBakeWithMoreLayersReplaysTheRaysAndBakesTheSame) {
  const TriangleMesh mesh = torus(GetParam());
  const BakeMesh bake_mesh(mesh);
  const Box box = paddedBox(mesh, 32);
  BakeRayCache cache;
  CubeBakeSettings settings;
  settings.resolution = 32;
  settings.layers = 2;
  // In the tube: rays leave it and pass the ring's far side, two intervals.
  settings.centre = glm::vec3(0.0f, -1.0f, 0.0f);
  settings.ray_cache = &cache;
  const CubeBakeResult fewer = bakeCube(bake_mesh, settings, box);
  EXPECT_GT(fewer.lost_surface_fraction, 0.01);
  settings.layers = 4;
  const CubeBakeResult replayed = bakeCube(bake_mesh, settings, box);
  EXPECT_EQ(cache.replayedBakes(), 1);
  settings.ray_cache = nullptr;
  const CubeBakeResult cast = bakeCube(bake_mesh, settings, box);
  for (int f = 0; f < kCubeFaces; ++f) expectSameGrid(replayed.cube.faces[f], cast.cube.faces[f]);
  EXPECT_EQ(replayed.lost_surface_fraction, cast.lost_surface_fraction);
  EXPECT_EQ(replayed.max_depth_complexity, cast.max_depth_complexity);
}

INSTANTIATE_TEST_SUITE_P(ClosedAndOpen, BakeRayCacheTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& param) { return param.param ? "Open" : "Closed"; });

}  // namespace
}  // namespace boxcast
