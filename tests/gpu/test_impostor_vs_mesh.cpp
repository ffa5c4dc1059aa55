// The foundation's end-to-end check: analytic shapes are written to OBJ, baked through the same
// path a user's mesh takes, rendered as impostors and as polygons from 14 directions (the 6 exact
// axis views among them), and compared. Validation layers are on; any error fails the test.
#include <cstdio>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/mesh_loader.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

struct Shape {
  const char* name;
  TriangleMesh mesh;
};

// (shape, representation): planar layers and the cube map are both held to the same bar.
class ImpostorVsMesh : public ::testing::TestWithParam<std::tuple<int, Representation>> {};

constexpr const char* kShapeNames[] = {"sphere", "cube", "torus"};

Shape shapeFor(int index) {
  switch (index) {
    case 0: return {kShapeNames[0], makeSphere(1.0f, 96)};
    case 1: return {kShapeNames[1], makeCube(1.5f)};
    default: return {kShapeNames[2], makeTorus(1.0f, 0.4f, 96, 48)};
  }
}

TEST_P(ImpostorVsMesh, SilhouetteAndDepthMatchGroundTruthFrom14Directions) {
  const auto [shape_index, representation] = GetParam();
  const Shape shape = shapeFor(shape_index);
  const bool cube = representation == Representation::cube;
  const auto dir = scratchFolder(std::string(shape.name) + (cube ? "_cube" : "_planar"));
  const auto obj = dir / (std::string(shape.name) + ".obj");
  writeObj(shape.mesh, obj);
  BakeSettings settings;
  settings.planar.resolution = 256;
  settings.cube_resolution = 256;
  settings.bake_planar = !cube;
  settings.bake_cube = cube;
  settings.report = false;
  const Pack pack = bakePackFromSource({obj, ""}, dir / "pack", settings);
  const TriangleMesh mesh = loadMesh(obj);  // what `render --mode mesh` draws
  const float diagonal = pack.manifest.box.diagonal();

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, 256, 256);
  const uint32_t pack_index = renderer.addPack(pack, glm::vec3(1.0f), representation);
  const uint32_t mesh_index = renderer.addMesh(mesh);
  ASSERT_EQ(pack_index, 0u);
  const VisibleSet one = oneInstanceAtOrigin();

  double worst_iou = 1.0, worst_depth = 0.0;
  for (const glm::vec3& view : fourteenViewDirections()) {
    FrameInput frame;
    frame.camera = cameraFor(pack.manifest.box, view);
    frame.impostors = &one;
    renderer.render(frame);
    const ColorImage impostor = renderer.readColor();
    const std::vector<float> impostor_depth = renderer.readViewDepth();
    frame.impostors = nullptr;
    frame.meshes = {{mesh_index, glm::mat4(1.0f), glm::vec3(0.75f)}};
    renderer.render(frame);
    const ViewComparison c =
        compareViews(impostor, impostor_depth, renderer.readColor(), renderer.readViewDepth());
    const double depth_fraction = c.median_depth_error / diagonal;
    SCOPED_TRACE(testing::Message() << shape.name << " viewed from (" << view.x << ", " << view.y
                                    << ", " << view.z << ")");
    EXPECT_GT(c.mesh_pixels, 2000u);  // the object really is on screen
    EXPECT_GE(c.iou, 0.98);
    EXPECT_LE(depth_fraction, 0.01);
    worst_iou = std::min(worst_iou, c.iou);
    worst_depth = std::max(worst_depth, depth_fraction);
  }
  std::printf("%s (%s): worst IoU %.4f, worst median depth error %.5f of the box diagonal\n",
              shape.name, cube ? "cube map" : "planar", worst_iou, worst_depth);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ImpostorVsMesh,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Values(Representation::planar,
                                                              Representation::cube)),
                         [](const auto& test_info) {
                           return std::string(kShapeNames[std::get<0>(test_info.param)]) +
                                  (std::get<1>(test_info.param) == Representation::cube ? "_cube" : "_planar");
                         });

}  // namespace
}  // namespace boxcast::test
