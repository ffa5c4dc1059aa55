// The demo's crystals (demo_scenes/crystal.h): closed and wound outwards, flat-faceted, seeded, and
// named by the procedural registry.
#include <cmath>

#include <gtest/gtest.h>

#include "demo_scenes/crystal.h"
#include "demo_scenes/procedural_meshes.h"
#include "mesh_checks.h"

namespace boxcast::test {
namespace {

TEST(Crystal, ClosedOutwardFlatFacetedAndSeeded) {
  for (uint32_t seed : {0u, 1u, 2u, 77u}) {
    SCOPED_TRACE(seed);
    const TriangleMesh crystal = makeCrystal(seed);
    EXPECT_EQ(crystal.triangles.size(), 24u);
    expectClosedAndOutward(crystal);
    // Every corner's normal is its own face's: facets, not a smoothed pebble.
    for (size_t t = 0; t < crystal.triangles.size(); ++t) {
      const glm::uvec3 tri = crystal.triangles[t];
      const glm::vec3 face = glm::normalize(glm::cross(crystal.positions[tri.y] - crystal.positions[tri.x],
                                                       crystal.positions[tri.z] - crystal.positions[tri.x]));
      for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(crystal.corner_normals[3 * t + size_t(k)], face), 0.9999f);
    }
    const Box b = crystal.bounds();
    EXPECT_GT(b.max.y - b.min.y, 1.4f);
    EXPECT_LT(b.max.x - b.min.x, 0.8f);
  }
  EXPECT_EQ(makeCrystal(5).positions, makeCrystal(5).positions);
  EXPECT_NE(makeCrystal(5).positions, makeCrystal(6).positions);
  EXPECT_EQ(proceduralMesh("procedural:crystal:5")->positions, makeCrystal(5).positions);
}

}  // namespace
}  // namespace boxcast::test
