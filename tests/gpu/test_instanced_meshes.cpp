// runtime/instanced_meshes.h (the polygon peer of `bench instances`) and runtime/fill_ceiling.h
// under validation: the peer draws what the impostor renderer draws (coverage and depth agree),
// picks each instance's LOD by projected error (near: full detail, far: coarse; also for a tiny
// stand-in target), reports the triangles it submits before and after drawing, and counts about
// one shaded fragment per covered pixel for one convex object. The ceiling pass times itself.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"
#include "runtime/fill_ceiling.h"
#include "runtime/instanced_meshes.h"

namespace boxcast::test {
namespace {

uint64_t covered(const std::vector<float>& depth) {
  return uint64_t(std::count_if(depth.begin(), depth.end(), [](float d) { return std::isfinite(d); }));
}

TEST(InstancedMeshes, MatchesImpostorsAndPicksLodsByProjectedError) {
  const auto dir = scratchFolder("instanced_meshes");
  const TriangleMesh fine = makeSphere(1.0f, 64), coarse = makeSphere(1.0f, 8);
  const Pack pack = bakePackFromMesh(fine, "sphere", dir / "sphere.pack", PlanarBakeSettings{});
  const MeshLod lods[] = {{fine, 0.0f}, {coarse, 0.05f}};

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  const uint32_t width = 256, height = 192;
  InstancedMeshes meshes(ctx, width, height), counting(ctx, width, height, true), tiny(ctx, 16, 12);
  for (InstancedMeshes* m : {&meshes, &counting, &tiny}) EXPECT_EQ(m->addMesh(lods, glm::vec3(0.8f)), 0u);
  tiny.setLodReferenceHeight(height);
  Renderer impostors(ctx, width, height);
  impostors.addPack(pack);

  Camera camera;
  camera.eye = {0.0f, 0.0f, 0.0f};
  camera.target = {0.0f, 0.0f, -1.0f};
  camera.near_plane = 0.1f;
  // Near: ~58 px per unit, so the coarse LOD's 0.05 would be ~3 px; far: ~0.06 px.
  VisibleSet visible;
  visible.instances = {{glm::vec4(-0.6f, 0.2f, -5.0f, 0.0f), glm::normalize(glm::vec4(0.1f, 0.2f, 0.3f, 1.0f)),
                        glm::vec4(1.0f, 1.2f, 0.8f, 0.0f)},
                       {glm::vec4(20.0f, -5.0f, -200.0f, 0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(6.0f, 6.0f, 6.0f, 0.0f)}};
  visible.pack_offsets = {0, 2};

  const uint64_t fine_triangles = fine.triangles.size(), coarse_triangles = coarse.triangles.size();
  std::vector<uint64_t> planned_lods;
  EXPECT_EQ(meshes.plannedTriangles(camera, visible, 1.0f, &planned_lods), fine_triangles + coarse_triangles);
  EXPECT_EQ(planned_lods, (std::vector<uint64_t>{1, 1}));
  meshes.render(camera, Light{}, visible, 1.0f);
  EXPECT_EQ(meshes.lastLodInstances(), (std::vector<uint64_t>{1, 1}));
  EXPECT_EQ(meshes.lastTriangles(), fine_triangles + coarse_triangles);
  tiny.render(camera, Light{}, visible, 1.0f);
  EXPECT_EQ(tiny.lastLodInstances(), (std::vector<uint64_t>{1, 1})) << "a stand-in target picks the same LODs";
  EXPECT_GT(meshes.lastTimes().total_ms, 0.0);
  EXPECT_TRUE(std::isfinite(meshes.lastTimes().total_ms));

  // Full detail for both (no LOD rule): what the impostors draw.
  meshes.render(camera, Light{}, visible, -1.0f);
  EXPECT_EQ(meshes.lastLodInstances(), (std::vector<uint64_t>{2, 0}));
  const std::vector<float> mesh_depth = meshes.readViewDepth();
  FrameInput frame;
  frame.camera = camera;
  frame.impostors = &visible;
  impostors.render(frame);
  const std::vector<float> impostor_depth = impostors.readViewDepth();
  const double mesh_px = double(covered(mesh_depth)), impostor_px = double(covered(impostor_depth));
  EXPECT_GT(mesh_px, 2000.0);
  EXPECT_NEAR(mesh_px / impostor_px, 1.0, 0.02);
  std::vector<float> differences;
  for (size_t i = 0; i < mesh_depth.size(); ++i)
    if (std::isfinite(mesh_depth[i]) && std::isfinite(impostor_depth[i]))
      differences.push_back(std::abs(mesh_depth[i] - impostor_depth[i]));
  ASSERT_FALSE(differences.empty());
  std::nth_element(differences.begin(), differences.begin() + differences.size() / 2, differences.end());
  EXPECT_LT(differences[differences.size() / 2], 0.02f) << "median |depth difference| (world units, sphere at ~5)";

  // Front to back, one convex object in front: about one shaded fragment per covered pixel.
  counting.render(camera, Light{}, visible, -1.0f);
  const double shaded = double(counting.lastShadedFragments());
  EXPECT_GE(shaded, 0.99 * mesh_px);
  EXPECT_LE(shaded, 1.2 * mesh_px);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

TEST(FillCeiling, TimesAFullScreenPass) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  FillCeiling ceiling(ctx, 320, 240);
  ceiling.render();  // the first draw compiles
  const double ms = ceiling.render();
  EXPECT_GT(ms, 0.0);
  EXPECT_LT(ms, 10000.0);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

}  // namespace
}  // namespace boxcast::test
