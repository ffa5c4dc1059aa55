// Caps on the GPU (shaders/shared/raycast.h, "Caps"): an open mesh's impostor shows what its mesh
// shows through a hole, on both paths (gl_FragDepth for one object, the nearest-hit pass for a
// crowd), against the same pack with its cap flags dropped (drawn as a closed mesh's pack is).
// The CPU side (bake, search) is tests/unit/test_open_mesh_caps.cpp.
#include <cstdio>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"
#include "runtime/vk_context.h"
#include "tests/open_shapes.h"

namespace boxcast::test {
namespace {

Pack bake(const TriangleMesh& mesh, const std::string& name, Representation representation) {
  BakeSettings settings;
  settings.bake_planar = representation == Representation::planar;
  settings.bake_cube = representation == Representation::cube;
  settings.planar.axis = 2;  // across the windowed box's windows at a slant (open_shapes.h)
  settings.fit_to_mesh = false;
  settings.report = false;
  const auto dir = scratchFolder("caps_" + name);
  Pack pack = bakePackFromMesh(mesh, name, dir / "pack", settings);
  std::filesystem::remove_all(dir);
  return pack;
}

// `pack` as it draws, and without its cap flags, one object (gl_FragDepth) or through the
// nearest-hit pass, against the mesh; from direction `view`.
struct Drawn {
  ImageComparison with_caps, without_caps;
};
Drawn draw(const Pack& pack, const TriangleMesh& mesh, Representation representation, glm::vec3 view,
           bool nearest_hit) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Drawn drawn;
  for (bool caps : {true, false}) {
    Pack drawn_pack = pack;
    if (!caps) {
      drawn_pack.planar.cap.clear();
      if (drawn_pack.cube)
        for (PlanarLayers& face : drawn_pack.cube->faces) face.cap.clear();
    }
    Renderer renderer(ctx, 256, 256);
    renderer.addPack(drawn_pack, glm::vec3(1.0f), representation);
    const uint32_t mesh_index = renderer.addMesh(mesh);
    // A few batches put even one instance through the nearest-hit pass.
    renderer.setOcclusionBatches(nearest_hit ? 2 : 0);
    const RenderedView impostor = renderImpostorView(renderer, pack.manifest.box, view);
    EXPECT_EQ(renderer.nearestHitLastFrame(), nearest_hit);
    const RenderedView truth = renderMeshView(renderer, pack.manifest.box, view, mesh_index);
    (caps ? drawn.with_caps : drawn.without_caps) =
        compareImages(impostor.color, impostor.depth, truth.color, truth.depth);
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  return drawn;
}

size_t extraPixels(const ImageComparison& c) { return c.impostor_pixels - c.both_pixels; }

class OpenMeshCaps : public ::testing::TestWithParam<bool> {};  // nearest-hit pass

TEST_P(OpenMeshCaps, ThroughWindowsThatLineUpTheBackgroundShows) {
  // Planar only: a cube map cannot see through them (tests/unit/test_open_mesh_caps.cpp says why).
  const TriangleMesh mesh = windowedBox();
  const Pack pack = bake(mesh, "windowed_box", Representation::planar);
  ASSERT_FALSE(pack.planar.cap.empty());
  const Drawn d = draw(pack, mesh, Representation::planar, windowAxis(), GetParam());
  std::printf("windowed box (%s): IoU %.4f with caps, %.4f without; extra pixels %zu, %zu; holes %.4f\n",
              GetParam() ? "nearest hit" : "one object", d.with_caps.iou, d.without_caps.iou,
              extraPixels(d.with_caps), extraPixels(d.without_caps), d.with_caps.hole_fraction);
  // Without caps the windows are drawn shut: a patch of thousands of pixels the mesh leaves open.
  EXPECT_GT(extraPixels(d.without_caps), 1000u);
  EXPECT_LT(extraPixels(d.with_caps), extraPixels(d.without_caps) / 10) << "the windows are open";
  EXPECT_GE(d.with_caps.iou, 0.97);
  EXPECT_LE(d.with_caps.hole_fraction, 0.01);
}

TEST_P(OpenMeshCaps, ThroughAnOpeningTheFarWallShowsAtItsDepth) {
  // The cube without its top face, seen from above: the mesh shows the inside of the bottom and
  // of the walls, which the impostor must show at their depth, not on the cap over the opening.
  TriangleMesh open;
  const TriangleMesh closed = makeCube(2.0f);
  open.positions = closed.positions;
  for (const glm::uvec3& t : closed.triangles)
    if (!(closed.positions[t.x].z > 0.99f && closed.positions[t.y].z > 0.99f && closed.positions[t.z].z > 0.99f))
      open.triangles.push_back(t);
  computeCornerNormals(open);
  for (Representation representation : {Representation::planar, Representation::cube}) {
    const bool cube = representation == Representation::cube;
    SCOPED_TRACE(cube ? "cube" : "planar");
    const Pack pack = bake(open, std::string("open_box_") + (cube ? "cube" : "planar"), representation);
    const double diagonal = pack.manifest.box.diagonal();
    const Drawn d = draw(pack, open, representation, glm::vec3(0.0f, 0.0f, 1.0f), GetParam());
    std::printf("open box (%s, %s): median depth %.5f with caps, %.5f without (of the diagonal); IoU %.4f\n",
                cube ? "cube" : "planar", GetParam() ? "nearest hit" : "one object",
                d.with_caps.median_depth_error / diagonal, d.without_caps.median_depth_error / diagonal,
                d.with_caps.iou);
    EXPECT_GT(d.without_caps.median_depth_error / diagonal, 0.05) << "the cap over the opening";
    // Planar: the walls stand along the bake axis, so a side closed between texel centres stands
    // for them, on a slant (dilateEmptyPairs): seen from inside at a glancing angle that costs
    // 0.6 % of the diagonal in the median (0.005 % for the cube map).
    EXPECT_LE(d.with_caps.median_depth_error / diagonal, cube ? 0.005 : 0.01);
    EXPECT_GE(d.with_caps.iou, 0.97);
    EXPECT_LE(d.with_caps.hole_fraction, 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, OpenMeshCaps, ::testing::Bool(),
                         [](const auto& test_info) { return test_info.param ? "nearest_hit" : "one_object"; });

}  // namespace
}  // namespace boxcast::test
