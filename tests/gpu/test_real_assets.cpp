// Real assets with materials and textures (Debian's assimp-testmodels, tests/test_models.h) look
// like their meshes in colour as well as in shape. Each is baked with the defaults and drawn from
// the 14 directions at 256 x 256; its mesh is drawn with the same camera in its own materials
// (`--mode mesh`'s rule: runtime/gpu_mesh.h). Per view: the mean colour error over the pixels both
// cover away from the silhouettes (runtime/image_metrics.h), IoU and holes. Every view is held to
// the shape bar (core/accuracy_bar.h) and to a colour bound a little above what was measured
// (docs/results/real_assets.md): the colour bar (kColorErrorBar, 4 levels of 255) where the asset
// meets it, and its measured figure where it does not yet (the spider's textures, finer than a
// pixel; the engine's surfaces lost past its 8 layers and its fins a pixel apart), so that a
// regression fails either way.
//
// The bar has teeth: the impostor is also compared with the same mesh drawn with its texture
// mirrored, and with its materials dropped, and those must exceed twice the bar.
//
// The CPU ray tracer draws the same materials: its image of a textured asset is held to the GPU
// mesh's colour within a level.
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

struct Figures {
  double colour_max = 0.0, colour_mean = 0.0, iou_min = 1.0, holes_max = 0.0;
};

// The impostor of `pack` against `truth` drawn as a mesh, from the 14 directions.
Figures compareWithMesh(VulkanContext& ctx, const Pack& pack, const TriangleMesh& truth) {
  Renderer renderer(ctx, kImageSide, kImageSide);
  renderer.addPack(pack, glm::vec3(1.0f));
  const uint32_t mesh_index = renderer.addMesh(truth);
  Figures f;
  int views = 0;
  for (const glm::vec3& view : fourteenViewDirections()) {
    const RenderedView impostor = renderImpostorView(renderer, pack.manifest.box, view);
    const RenderedView mesh = renderMeshView(renderer, pack.manifest.box, view, mesh_index, groundTruthTint(truth));
    const ImageComparison c = compareImages(impostor.color, impostor.depth, mesh.color, mesh.depth);
    f.colour_max = std::max(f.colour_max, c.mean_color_error);
    f.colour_mean += c.mean_color_error;
    f.iou_min = std::min(f.iou_min, c.iou);
    f.holes_max = std::max(f.holes_max, c.hole_fraction);
    ++views;
  }
  f.colour_mean /= views;
  return f;
}

struct AssetCase {
  const char* name;
  const char* path;
  double colour_bound;  // worst view, levels; <= kColorErrorBar where the asset meets the bar
};

class RealAssets : public ::testing::TestWithParam<AssetCase> {};

TEST_P(RealAssets, LookLikeTheirMeshInColourFromEveryView) {
  const AssetCase& c = GetParam();
  const TriangleMesh mesh = loadMesh(assimpModel(c.path));
  ASSERT_TRUE(mesh.hasColour()) << c.path;
  const fs::path dir = scratchFolder(std::string("asset_") + c.name);
  const Pack pack = bakePackFromMesh(mesh, c.name, dir / "pack", BakeSettings{});
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  const Figures f = compareWithMesh(ctx, pack, mesh);
  std::printf("%-22s colour: worst %.2f mean %.2f levels | IoU %.4f holes %.4f\n", c.name, f.colour_max, f.colour_mean,
              f.iou_min, f.holes_max);
  EXPECT_LE(f.colour_max, c.colour_bound);
  EXPECT_GE(f.iou_min, kIouBar);
  EXPECT_LE(f.holes_max, kHoleBar);
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, RealAssets,
    // Measured worst views (levels): boxes 1.55, duck 2.71, vertex colours 1.08, spider 5.04, engine 33.5.
    ::testing::Values(AssetCase{"box_gltf", "glTF2/BoxTextured-glTF/BoxTextured.gltf", 2.0},
                      AssetCase{"box_glb", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 2.0},
                      AssetCase{"box_embedded", "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", 2.0},
                      AssetCase{"duck_dae", "Collada/duck.dae", 3.2},
                      AssetCase{"vcolors_dae", "Collada/kwxport_test_vcolors.dae", 1.5},
                      AssetCase{"spider_obj", "OBJ/spider.obj", 5.5},  // short of the bar
                      AssetCase{"engine_glb", "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 36.0}),
    [](const ::testing::TestParamInfo<AssetCase>& param) { return std::string(param.param.name); });

// The texture mirrored left to right: the same colours, in the wrong places.
std::shared_ptr<const AlbedoImage> mirrored(const AlbedoImage& image) {
  auto out = std::make_shared<AlbedoImage>(image);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 4; ++c)
        out->rgba8[4 * (size_t(y) * image.width + x) + c] =
            image.rgba8[4 * (size_t(y) * image.width + (image.width - 1 - x)) + c];
  return out;
}

TEST(RealAssetColour, ASwappedTextureOrADroppedMaterialFailsTheBar) {
  const TriangleMesh duck = loadMesh(assimpModel("Collada/duck.dae"));
  const fs::path dir = scratchFolder("asset_teeth");
  const Pack pack = bakePackFromMesh(duck, "duck", dir / "pack", BakeSettings{});
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);

  TriangleMesh swapped = duck;
  ASSERT_FALSE(swapped.materials.empty());
  for (SurfaceMaterial& m : swapped.materials)
    if (m.texture) m.texture = mirrored(*m.texture);
  const Figures wrong_texture = compareWithMesh(ctx, pack, swapped);

  TriangleMesh dropped = duck;
  dropped.materials.clear();
  dropped.triangle_materials.clear();
  const Figures no_material = compareWithMesh(ctx, pack, dropped);
  std::printf("duck against a swapped texture: worst %.2f levels; without its material: worst %.2f levels\n",
              wrong_texture.colour_max, no_material.colour_max);
  // Measured 10.9 and 76.5 levels: both far above the duck's own 2.7.
  EXPECT_GT(wrong_texture.colour_max, 2.0 * kColorErrorBar);
  EXPECT_GT(no_material.colour_max, 2.0 * kColorErrorBar);
}

TEST(RealAssetColour, TheRayTracerDrawsTheMeshesMaterials) {
  const TriangleMesh mesh = loadMesh(assimpModel("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  const Box box = mesh.bounds();
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kImageSide, kImageSide);
  const uint32_t mesh_index = renderer.addMesh(mesh);
  TracedScene traced;
  traced.addObject({traced.addMesh(TriangleMesh(mesh)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
  traced.commit();
  ProceduralSky sky;
  const TraceSettings settings;
  double worst = 0.0;
  for (const glm::vec3& view : fourteenViewDirections()) {
    const RenderedView raster = renderMeshView(renderer, box, view, mesh_index, groundTruthTint(mesh));
    const TracedImage image = traceImage(traced, sky, settings, raster.camera, kImageSide, kImageSide);
    const ImageComparison c =
        compareImages(ColorImage{image.width, image.height, image.rgba}, image.view_depth, raster.color, raster.depth);
    worst = std::max(worst, c.mean_color_error);
  }
  std::printf("textured box, ray tracer against the GPU mesh: worst view %.2f levels\n", worst);
  EXPECT_LE(worst, 1.0);
}

}  // namespace
}  // namespace boxcast::test
