// Every search method (runtime/pipelines.h, SearchMethod) on lavapipe, validation on:
//   * against the mesh ground truth: sphere, cube and torus, planar layers and cube map, 14 views,
//     held to the Shapes bar of test_impostor_vs_mesh.cpp (IoU >= 0.98, median depth error <= 1 %
//     of the diagonal) and, for the 99th percentile, to a bound derived from linear + binary's own;
//   * against the CPU reference of the same shared header (as test_cpu_reference.cpp does for the
//     default): per pixel coverage and depth, so the GPU really runs each method and, for the skip,
//     really reads the pyramid uploaded as mip levels 1.. of the depth image.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cube_raycast.h"
#include "raycast.h"
#include "render_compare.h"

namespace boxcast::test {
namespace {

// Every method is held to the bar with the shared default budget, Risser's 10 + 8 (the skip: a
// walk of 40 steps, then marching with 8 refinements), as `render` and the benches use it.
ImpostorVariant variantFor(SearchMethod m) {
  ImpostorVariant v;
  v.search = m;
  return v;
}

class SearchVsMesh : public ::testing::TestWithParam<std::tuple<int, Representation>> {};

TEST_P(SearchVsMesh, EveryMethodMatchesTheGroundTruthFrom14Directions) {
  const auto [shape_index, representation] = GetParam();
  const bool cube = representation == Representation::cube;
  const std::string name = kShapeNames[shape_index];
  const auto dir = scratchFolder("search_" + shapeCaseName(shape_index, representation));
  const auto [pack, mesh] = bakeShapeFromObj(shape_index, representation, dir);
  const float diagonal = pack.manifest.box.diagonal();
  const std::vector<glm::vec3> views = fourteenViewDirections();

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  // The ground truth once per view.
  std::vector<ColorImage> mesh_color;
  std::vector<std::vector<float>> mesh_depth;
  {
    Renderer renderer(ctx, 256, 256);
    const uint32_t mesh_index = renderer.addMesh(mesh);
    for (const glm::vec3& view : views) {
      RenderedView truth = renderMeshView(renderer, pack.manifest.box, view, mesh_index);
      mesh_color.push_back(std::move(truth.color));
      mesh_depth.push_back(std::move(truth.depth));
    }
  }
  double reference_p99 = 0.0;  // linear + binary's worst per-view p99, the first method run
  for (SearchMethod method : kSearchMethods) {
    SCOPED_TRACE(testing::Message() << name << (cube ? " cube map, " : " planar, ") << searchMethodName(method));
    Renderer renderer(ctx, 256, 256, variantFor(method));
    renderer.addPack(pack, glm::vec3(1.0f), representation);
    double worst_iou = 1.0, worst_median = 0.0, worst_p99 = 0.0;
    for (size_t v = 0; v < views.size(); ++v) {
      const RenderedView impostor = renderImpostorView(renderer, pack.manifest.box, views[v]);
      const ViewComparison c = compareViews(impostor.color, impostor.depth, mesh_color[v], mesh_depth[v]);
      SCOPED_TRACE(testing::Message() << "view (" << views[v].x << ", " << views[v].y << ", " << views[v].z << ")");
      EXPECT_GT(c.mesh_pixels, 2000u);
      EXPECT_GE(c.iou, 0.98);
      EXPECT_LE(c.median_depth_error / diagonal, 0.01);
      worst_iou = std::min(worst_iou, c.iou);
      worst_median = std::max(worst_median, c.median_depth_error / diagonal);
      worst_p99 = std::max(worst_p99, c.p99_depth_error / diagonal);
    }
    if (method == SearchMethod::linear_binary) reference_p99 = worst_p99;
    // No method may be much worse than the default in its tail: 1.5x its worst view's p99, plus a
    // floor of 0.2 % of the diagonal (the default's p99 on the sphere is about 0.05 %).
    EXPECT_LE(worst_p99, 1.5 * reference_p99 + 0.002);
    std::printf("%s (%s) %-16s worst IoU %.4f, worst median depth error %.5f, worst p99 %.5f of the diagonal\n",
                name.c_str(), cube ? "cube map" : "planar", searchMethodName(method), worst_iou, worst_median,
                worst_p99);
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Shapes, SearchVsMesh,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Values(Representation::planar, Representation::cube)),
                         [](const auto& param_info) {
                           return shapeCaseName(std::get<0>(param_info.param), std::get<1>(param_info.param));
                         });

// --- GPU against the CPU reference, per method -------------------------------------------------

// Every method's variant, in kSearchMethods order (linear + binary first).
std::vector<ImpostorVariant> everyMethod() {
  std::vector<ImpostorVariant> variants;
  for (SearchMethod method : kSearchMethods) variants.push_back(variantFor(method));
  return variants;
}

TEST(SearchMethodsCpuReference, GpuPlanarAgreesWithTheSharedRaycastForEveryMethod) {
  const auto dir = scratchFolder("search_cpu_reference");
  const Pack pack = bakeReferenceTorus(dir, Representation::planar);
  const std::vector<glm::vec4> texels = halfTexels(pack.planar);
  const shader::LayerTexture tex{pack.planar.resolution, pack.planar.resolution, texels.data()};
  const shader::LayerPyramid pyramid = shader::buildLayerPyramid(tex);
  ASSERT_EQ(shader::pyramidLevels(pyramid), 8);  // 128 .. 1
  expectVariantsMatchCpu(pack, Representation::planar, everyMethod(),
                         [&](const ImpostorVariant& v, glm::vec3 eye, glm::vec3 back, float t_near) {
                           return shader::castPlanarImpostorSearch(tex, pyramid, glm::vec4(1, 1, 0, 0), eye, back,
                                                                   t_near, pack.planar.axis, int(v.search),
                                                                   v.linear_steps, v.refine_steps,
                                                                   referencePixelAngle(pack), pack.manifest.box.size());
                         });
  std::filesystem::remove_all(dir);
}

TEST(SearchMethodsCpuReference, GpuCubeMapAgreesWithTheSharedRaycastForEveryMethod) {
  const auto dir = scratchFolder("search_cpu_reference_cube");
  const Pack pack = bakeReferenceTorus(dir, Representation::cube);
  ASSERT_TRUE(pack.cube.has_value());
  const CubeReference ref = cubeReference(pack);
  expectVariantsMatchCpu(pack, Representation::cube, everyMethod(),
                         [&](const ImpostorVariant& v, glm::vec3 eye, glm::vec3 back, float t_near) {
                           return shader::castCubeImpostorSearch(ref.texture, glm::vec4(1, 1, 0, 0), ref.centre,
                                                                 ref.scale, eye, back, t_near, int(v.search),
                                                                 v.linear_steps, v.refine_steps,
                                                                 referencePixelAngle(pack), pack.manifest.box.size());
                         });
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
