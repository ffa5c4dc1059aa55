// Cube-map bake and the shared cube ray-cast: face mapping, torus (centre outside the mesh) and
// sphere (centre inside) layers with analytic answers, and the reprojection report.
#include <cmath>

#include <gtest/gtest.h>

#include "baker/bake_report.h"
#include "baker/cube_bake.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"
#include "shaders/shared/cube_raycast.h"

namespace boxcast {
namespace {

TEST(CubeFaceUv, RoundTripsAndSeamsAreWellDefined) {
  for (int face = 0; face < 6; ++face)
    for (float u : {0.1f, 0.5f, 0.93f})
      for (float v : {0.2f, 0.5f, 0.77f}) {
        const shader::CubeCoord c = shader::cubeFaceUv(shader::cubeDirection(face, {u, v}) * 3.0f);
        EXPECT_EQ(c.face, face);
        EXPECT_NEAR(c.uv.x, u, 1e-6f);
        EXPECT_NEAR(c.uv.y, v, 1e-6f);
      }
  // Seams and corners: ties go to x, then y; the uv lies on the shared edge.
  EXPECT_EQ(shader::cubeFaceUv({1, 1, 0}).face, 0);
  EXPECT_EQ(shader::cubeFaceUv({0, 1, 1}).face, 2);
  EXPECT_EQ(shader::cubeFaceUv({-1, -1, -1}).face, 1);
  EXPECT_EQ(shader::cubeFaceUv({1, 1, 0}).uv.y, 0.0f);
  EXPECT_EQ(shader::cubeFaceUv({0, 0, 0}).face, 0);
  EXPECT_EQ(shader::cubeFaceUv({-0.0f, 0, 0}).face, 0);
}

CubeBakeResult bakeAt(const TriangleMesh& mesh, int resolution, Box* box_out = nullptr) {
  const Box box = paddedBox(mesh, 64);
  if (box_out) *box_out = box;
  CubeBakeSettings s;
  s.resolution = resolution;
  return bakeCube(mesh, s, box);
}

TEST(CubeBake, SphereFromInsideStartsAtZeroAndExitsAtTheRadius) {
  Box box;
  const CubeBakeResult r = bakeAt(makeSphere(1.0f, 96), 16, &box);
  EXPECT_LT(glm::length(r.cube.centre - box.centre()), 1e-5f);
  EXPECT_EQ(r.lost_surface_fraction, 0.0);
  for (const PlanarLayers& face : r.cube.faces)
    for (size_t t = 0; t < face.texelCount(); ++t) {
      EXPECT_EQ(face.depth[t * 4], 0.0f);  // the centre is inside: interval starts at 0
      EXPECT_NEAR(face.depth[t * 4 + 1] * r.cube.radius, 1.0f, 2e-3f);
      EXPECT_GT(face.depth[t * 4 + 2], face.depth[t * 4 + 3]);  // second pair empty (inverted)
    }
}

TEST(CubeBake, TorusFromTheHoleFirstCrossingIsAnEntry) {
  Box box;
  const float major = 1.0f, minor = 0.25f;
  const CubeBakeResult r = bakeAt(makeTorus(major, minor, 96, 48), 32, &box);
  EXPECT_LT(glm::length(r.cube.centre - box.centre()), 1e-5f);
  EXPECT_EQ(r.lost_surface_fraction, 0.0);
  // The +X face's middle texel looks along +x through the tube: entry 0.75, exit 1.25.
  const PlanarLayers& px = r.cube.faces[0];
  const glm::vec3 dir = glm::normalize(shader::cubeDirection(0, {(15.5f) / 32.0f, (15.5f) / 32.0f}));
  ASSERT_LT(std::abs(dir.y) + std::abs(dir.z), 0.1f);
  const size_t at = px.index(15, 15, 0);
  EXPECT_NEAR(px.depth[at] * r.cube.radius, major - minor, 0.02f);
  EXPECT_NEAR(px.depth[at + 1] * r.cube.radius, major + minor, 0.02f);
  // Looking up (+Z) misses the torus: every pair empty.
  const PlanarLayers& pz = r.cube.faces[4];
  EXPECT_GT(pz.depth[pz.index(16, 16, 0)], pz.depth[pz.index(16, 16, 1)]);
  // The shared inside test: a point in the tube is inside, the hole's centre is not.
  std::vector<glm::vec4> texels[6];
  shader::CubeLayerTexture tex;
  for (int f = 0; f < 6; ++f) {
    for (size_t t = 0; t < r.cube.faces[f].texelCount(); ++t)
      texels[f].emplace_back(r.cube.faces[f].depth[4 * t], r.cube.faces[f].depth[4 * t + 1],
                             r.cube.faces[f].depth[4 * t + 2], r.cube.faces[f].depth[4 * t + 3]);
    tex.faces[f] = {32, 32, texels[f].data()};
  }
  const glm::vec4 still(1, 1, 0, 0);
  const glm::vec3 to_q = glm::vec3(1.0f / r.cube.radius);
  EXPECT_TRUE(shader::insideCube(tex, still, (glm::vec3(0, 1.0f, 0) - r.cube.centre) * to_q));
  EXPECT_FALSE(shader::insideCube(tex, still, (glm::vec3(0, 0.5f, 0) - r.cube.centre) * to_q));
  EXPECT_FALSE(shader::insideCube(tex, still, (glm::vec3(0, 0, 0.1f) - r.cube.centre) * to_q));
}

TEST(BakeReport, SphereCubeTorusReprojectWell) {
  const TriangleMesh meshes[] = {makeSphere(1.0f, 96), makeCube(2.0f), makeTorus(1.0f, 0.3f, 96, 48)};
  for (const TriangleMesh& mesh : meshes) {
    PlanarBakeSettings ps;
    ps.resolution = 128;
    const PlanarBakeResult planar = bakePlanar(mesh, ps);
    const ReprojectionCheck p = checkPlanar(mesh, planar.layers, planar.box, 48);
    EXPECT_EQ(p.view_count, 14);
    EXPECT_GT(p.silhouette_iou, 0.97);
    EXPECT_LT(p.median_depth_error, 0.005);
    CubeBakeSettings cs;
    cs.resolution = 64;
    const CubeBakeResult cube = bakeCube(mesh, cs, planar.box);
    const ReprojectionCheck c = checkCube(mesh, cube.cube, planar.box, 48);
    EXPECT_GT(c.silhouette_iou, 0.95);
    EXPECT_LT(c.median_depth_error, 0.01);
    std::printf("planar IoU %.4f med %.5f p99 %.5f | cube IoU %.4f med %.5f p99 %.5f lost %.4f\n", p.silhouette_iou,
                p.median_depth_error, p.p99_depth_error, c.silhouette_iou, c.median_depth_error, c.p99_depth_error,
                cube.lost_surface_fraction);
  }
}

}  // namespace
}  // namespace boxcast
