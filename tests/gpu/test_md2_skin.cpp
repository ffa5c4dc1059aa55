// Quake's sydney (assimp-testmodels' MD2, whose header names no skin; sydney.bmp lies beside her)
// bakes in her skin, and the three modes draw it alike: the impostor against her mesh drawn in its
// own materials (`--mode mesh`'s rule, runtime/gpu_mesh.h) from the 14 directions, its worst view
// held a little above the figure measured (docs/results/real_assets.md); the mesh drawn without
// its skin differs from it by far more, so the skin is what is compared; and the CPU ray tracer
// (`--mode raytrace`) draws the same skin as the GPU mesh.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/mesh_loader.h"
#include "core/accuracy_bar.h"
#include "raytrace/environment.h"
#include "raytrace/ray_tracer.h"
#include "raytrace/traced_scene.h"
#include "render_compare.h"
#include "runtime/vk_context.h"
#include "tests/test_models.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kImageSide = 256;

TEST(Md2Skin, SydneyBakesInHerSkinAndEveryModeDrawsIt) {
  const TriangleMesh mesh = loadMesh(assimpModel("MD2/sydney.md2"));
  ASSERT_TRUE(std::any_of(mesh.materials.begin(), mesh.materials.end(),
                          [](const SurfaceMaterial& m) { return m.texture != nullptr; }));
  TriangleMesh grey = mesh;  // as she baked before her skin was found
  grey.materials.clear();
  grey.triangle_materials.clear();
  grey.corner_uvs.clear();
  const Pack pack = bakePackFromMesh(mesh, "sydney", scratchFolder("md2_skin") / "pack", BakeSettings{});
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kImageSide, kImageSide);
  renderer.addPack(pack, glm::vec3(1.0f));
  const uint32_t skinned = renderer.addMesh(mesh), untextured = renderer.addMesh(grey);
  double worst = 0.0, mean = 0.0, against_grey = 1e9, baked_grey = 1e9;
  for (const glm::vec3& view : fourteenViewDirections()) {
    const RenderedView impostor = renderImpostorView(renderer, pack.manifest.box, view);
    const RenderedView truth = renderMeshView(renderer, pack.manifest.box, view, skinned, groundTruthTint(mesh));
    const RenderedView plain = renderMeshView(renderer, pack.manifest.box, view, untextured, groundTruthTint(grey));
    const ImageComparison c = compareImages(impostor.color, impostor.depth, truth.color, truth.depth);
    worst = std::max(worst, c.mean_color_error);
    mean += c.mean_color_error / 14.0;
    const ImageComparison g = compareImages(plain.color, plain.depth, truth.color, truth.depth);
    against_grey = std::min(against_grey, g.mean_color_error);
    const ImageComparison b = compareImages(impostor.color, impostor.depth, plain.color, plain.depth);
    baked_grey = std::min(baked_grey, b.mean_color_error);
  }
  std::printf("sydney impostor against her mesh: worst view %.2f levels, mean %.2f; against her untextured mesh: "
              "nearest view %.2f; her mesh against it untextured: nearest view %.2f levels\n",
              worst, mean, baked_grey, against_grey);
  EXPECT_LE(worst, 6.0);
  EXPECT_LE(mean, 2.6);
  // Her skin is in the bake: the impostor is far from the grey she baked before, in every view.
  EXPECT_GT(baked_grey, 4.0 * kColorErrorBar);
  EXPECT_GT(against_grey, 4.0 * kColorErrorBar);

  // The ray tracer's image of the same mesh, from three of the views.
  TracedScene traced;
  traced.addObject({traced.addMesh(TriangleMesh(mesh)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
  traced.commit();
  ProceduralSky sky;
  const TraceSettings settings;
  double traced_worst = 0.0;
  const auto views = fourteenViewDirections();
  for (size_t v = 0; v < views.size(); v += 5) {
    const RenderedView raster =
        renderMeshView(renderer, pack.manifest.box, views[v], skinned, groundTruthTint(mesh));
    const TracedImage image = traceImage(traced, sky, settings, raster.camera, kImageSide, kImageSide);
    const ImageComparison c =
        compareImages(ColorImage{image.width, image.height, image.rgba}, image.view_depth, raster.color, raster.depth);
    traced_worst = std::max(traced_worst, c.mean_color_error);
  }
  std::printf("sydney, ray tracer against the GPU mesh: worst of 3 views %.2f levels\n", traced_worst);
  EXPECT_LE(traced_worst, 1.0);
}

}  // namespace
}  // namespace boxcast::test
