// Bake rays that pass exactly through a shared vertex or along a shared edge. Embree reports one
// hit per triangle there (or, watertight, only some of them); each must still count as one entry
// or exit, or the texel's interval is lost (the 192-segment sphere's pole fan, issue 3 bug).
#include <gtest/gtest.h>

#include <cmath>

#include "baker/cube_bake.h"
#include "baker/planar_bake.h"
#include "baker/ray_scene.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {

// A bipyramid around z: `segments` triangles meet at each apex (0, 0, +-1); the equator is a
// regular polygon of radius 1 in z = 0.
TriangleMesh makeBipyramid(int segments) {
  TriangleMesh mesh;
  mesh.positions = {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)};
  for (int k = 0; k < segments; ++k) {
    const float a = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k) / static_cast<float>(segments);
    mesh.positions.emplace_back(std::cos(a), std::sin(a), 0.0f);
  }
  for (int k = 0; k < segments; ++k) {
    const uint32_t a = 2 + k, b = 2 + (k + 1) % segments;
    mesh.triangles.emplace_back(0, a, b);  // CCW seen from +z: normal points up and out
    mesh.triangles.emplace_back(1, b, a);
  }
  computeCornerNormals(mesh);
  return mesh;
}

// The octahedron |x| + |y| + |z| = 1: every edge is shared by two faces facing the same way along
// z (the edges in the planes x = 0 and y = 0), four faces meet at each apex.
TriangleMesh makeOctahedron() {
  TriangleMesh mesh;
  mesh.positions = {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0),
                    glm::vec3(0, -1, 0), glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)};
  for (const uint32_t x : {0u, 1u})
    for (const uint32_t y : {2u, 3u})
      for (const uint32_t z : {4u, 5u}) {
        glm::uvec3 t(x, y, z);
        const glm::vec3 n = glm::cross(mesh.positions[y] - mesh.positions[x], mesh.positions[z] - mesh.positions[x]);
        if (glm::dot(n, mesh.positions[x] + mesh.positions[y] + mesh.positions[z]) < 0.0f) std::swap(t.y, t.z);
        mesh.triangles.push_back(t);
      }
  computeCornerNormals(mesh);
  return mesh;
}

PlanarBakeSettings alongZ(int resolution) {
  PlanarBakeSettings s;
  s.resolution = resolution;
  s.layers = 4;
  s.axis = 2;
  return s;
}

// Box [-1.25, 1.25]^3 at resolution 5: texel centres at -1, -0.5, 0, 0.5, 1 exactly in float.
const Box kBox{glm::vec3(-1.25f), glm::vec3(1.25f)};

void expectInterval(const PlanarLayers& layers, int i, int j, float entry, float exit) {
  const size_t at = layers.index(i, j, 0);
  EXPECT_NEAR(layers.depth[at], entry, 1e-5f) << "texel " << i << "," << j;
  EXPECT_NEAR(layers.depth[at + 1], exit, 1e-5f) << "texel " << i << "," << j;
  // One interval only: the second pair stays empty (inverted).
  EXPECT_GT(layers.depth[at + 2], layers.depth[at + 3]) << "texel " << i << "," << j << " has a second interval";
}

TEST(BakeRobust, RayThroughAVertexSharedByManyTrianglesKeepsItsInterval) {
  for (const int segments : {4, 7, 96, 192}) {
    SCOPED_TRACE(segments);
    const PlanarBakeResult bake = bakePlanarInBox(makeBipyramid(segments), alongZ(5), kBox);
    // Texel (2, 2): the ray x = y = 0 runs through both apexes.
    expectInterval(bake.layers, 2, 2, (1.25f - 1.0f) / 2.5f, (1.25f + 1.0f) / 2.5f);
    EXPECT_EQ(bake.lost_surface_fraction, 0.0);
  }
}

TEST(BakeRobust, RayAlongASharedEdgeKeepsItsInterval) {
  const PlanarBakeResult bake = bakePlanarInBox(makeOctahedron(), alongZ(5), kBox);
  // x = 0, y = +-0.5: the ray crosses the edges (0, +-1, 0)-(0, 0, +-1) at z = -+0.5.
  for (const int j : {1, 3}) expectInterval(bake.layers, 2, j, 0.75f / 2.5f, 1.75f / 2.5f);
  for (const int i : {1, 3}) expectInterval(bake.layers, i, 2, 0.75f / 2.5f, 1.75f / 2.5f);
  expectInterval(bake.layers, 2, 2, 0.25f / 2.5f, 2.25f / 2.5f);  // through the apexes
  EXPECT_EQ(bake.lost_surface_fraction, 0.0);
}

TEST(BakeRobust, SphereRaysAlongPoleFanEdgesKeepTheirInterval) {
  // The reported case: 64^2 along z, 192 segments; texels (31,32) and (32,32) run along edges of
  // the pole fan (phi = 135 and 45 degrees). 256 segments hit it at texel (30,33).
  for (const int segments : {128, 192, 256}) {
    SCOPED_TRACE(segments);
    const PlanarBakeResult bake = bakePlanar(makeSphere(1.0f, segments), alongZ(64));
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const size_t at = bake.layers.index(i, j, 0);
        const float x = bake.box.min.x + (i + 0.5f) / 64.0f * bake.box.size().x;
        const float y = bake.box.min.y + (j + 0.5f) / 64.0f * bake.box.size().y;
        if (x * x + y * y > 0.9f) continue;  // well inside the silhouette: must be covered
        ASSERT_LT(bake.layers.depth[at], bake.layers.depth[at + 1]) << "texel " << i << "," << j;
      }
    EXPECT_EQ(bake.lost_surface_fraction, 0.0);
  }
}

TEST(BakeRobust, CubeRayThroughAnApexFromInside) {
  CubeBakeSettings settings;
  settings.resolution = 5;  // the face centre texel looks exactly along the axis
  settings.layers = 4;
  settings.centre = glm::vec3(0.0f);
  const CubeBakeResult bake = bakeCube(makeBipyramid(192), settings, kBox);
  const float radius = bake.cube.radius;
  for (const int face : {4, 5}) {  // +z and -z: straight at an apex shared by 192 triangles
    const PlanarLayers& f = bake.cube.faces[face];
    const size_t at = f.index(2, 2, 0);
    EXPECT_EQ(f.depth[at], 0.0f) << face;  // the centre is inside
    EXPECT_NEAR(f.depth[at + 1], 1.0f / radius, 1e-5f) << face;
  }
  EXPECT_EQ(bake.lost_surface_fraction, 0.0);
}

TEST(SurfaceEvents, CoincidentHitsMergeBySignAndSilhouettesGraze) {
  // Faces 0, 1 point against +z (entries), 2, 3 along it (exits).
  const std::vector<glm::vec3> normal = {glm::vec3(0, 0, -1), glm::vec3(0.1f, 0, -1), glm::vec3(0, 0, 1),
                                         glm::vec3(0, 0.2f, 1)};
  const glm::vec3 d(0, 0, 1);
  std::vector<SurfaceEvent> events;
  // Two entries at one t (shared edge), a silhouette edge (entry + exit at one t), two exits.
  const std::vector<Crossing> crossings = {{0.25f, 0, 0, 0}, {0.25f + 1e-7f, 1, 0, 0}, {0.5f, 1, 0, 0},
                                           {0.5f, 2, 0, 0},  {0.75f, 2, 0, 0},        {0.75f, 3, 0, 0}};
  surfaceEvents(crossings, normal, d, 1e-5f, events);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].side, -1);
  EXPECT_EQ(events[0].crossing->t, 0.25f);
  EXPECT_EQ(events[1].side, +1);
  RayIntervals found;
  intervalsAlong(events, 0, found);
  ASSERT_EQ(found.intervals.size(), 1u);
  EXPECT_EQ(found.stray, 0);
  EXPECT_EQ(found.intervals[0].exit->t, 0.75f);
  // Crossings farther apart than epsilon stay separate: a thin shell keeps its two surfaces.
  surfaceEvents({{0.25f, 0, 0, 0}, {0.25f + 1e-4f, 2, 0, 0}}, normal, d, 1e-5f, events);
  EXPECT_EQ(events.size(), 2u);
}

}  // namespace
}  // namespace boxcast
