// The foundation's end-to-end check: analytic shapes are written to OBJ, baked through the same
// path a user's mesh takes, rendered as impostors and as polygons from 14 directions (the 6 exact
// axis views among them), and compared. Validation layers are on; any error fails the test.
#include <cstdio>

#include <gtest/gtest.h>

#include "render_compare.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

// (shape, representation): planar layers and the cube map are both held to the same bar.
class ImpostorVsMesh : public ::testing::TestWithParam<std::tuple<int, Representation>> {};

TEST_P(ImpostorVsMesh, SilhouetteAndDepthMatchGroundTruthFrom14Directions) {
  const auto [shape_index, representation] = GetParam();
  const char* name = kShapeNames[shape_index];
  const bool cube = representation == Representation::cube;
  const auto dir = scratchFolder(shapeCaseName(shape_index, representation));
  // `mesh` is the OBJ loaded back: what `render --mode mesh` draws.
  const auto [pack, mesh] = bakeShapeFromObj(shape_index, representation, dir);
  const float diagonal = pack.manifest.box.diagonal();

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, 256, 256);
  const uint32_t pack_index = renderer.addPack(pack, glm::vec3(1.0f), representation);
  const uint32_t mesh_index = renderer.addMesh(mesh);
  ASSERT_EQ(pack_index, 0u);

  double worst_iou = 1.0, worst_depth = 0.0;
  for (const glm::vec3& view : fourteenViewDirections()) {
    const RenderedView impostor = renderImpostorView(renderer, pack.manifest.box, view);
    const RenderedView truth = renderMeshView(renderer, pack.manifest.box, view, mesh_index);
    const ViewComparison c = compareViews(impostor.color, impostor.depth, truth.color, truth.depth);
    const double depth_fraction = c.median_depth_error / diagonal;
    SCOPED_TRACE(testing::Message() << name << " viewed from (" << view.x << ", " << view.y
                                    << ", " << view.z << ")");
    EXPECT_GT(c.mesh_pixels, 2000u);  // the object really is on screen
    EXPECT_GE(c.iou, 0.98);
    EXPECT_LE(depth_fraction, 0.01);
    worst_iou = std::min(worst_iou, c.iou);
    worst_depth = std::max(worst_depth, depth_fraction);
  }
  std::printf("%s (%s): worst IoU %.4f, worst median depth error %.5f of the box diagonal\n",
              name, cube ? "cube map" : "planar", worst_iou, worst_depth);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ImpostorVsMesh,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Values(Representation::planar,
                                                              Representation::cube)),
                         [](const auto& test_info) {
                           return shapeCaseName(std::get<0>(test_info.param), std::get<1>(test_info.param));
                         });

}  // namespace
}  // namespace boxcast::test
