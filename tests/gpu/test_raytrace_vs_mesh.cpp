// The CPU ray tracer against the rasterised mesh (`render --mode raytrace` against `--mode mesh`):
// with no effect on they see the same mesh with the same camera, light and shading, so they agree
// up to raster-versus-ray differences (the rasteriser's edge rule at the silhouette, interpolation
// in screen space). On real meshes of the corpus, from the 14 standard views, in process; and once
// through the command line, whose two modes must build the same camera and light.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "raytrace/ray_tracer.h"
#include "render_compare.h"
#include "runtime/image_metrics.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kSide = 256;

// Colour over the pixels both cover: the mean of |difference| per channel (0..255) and the
// fraction of pixels where some channel differs by more than two levels.
struct ColourAgreement {
  double mean_abs = 0.0, off_by_more_than_two = 0.0;
};

ColourAgreement colourAgreement(const ColorImage& a, const std::vector<float>& a_depth, const ColorImage& b,
                                const std::vector<float>& b_depth) {
  double sum = 0.0;
  size_t both = 0, off = 0;
  for (size_t p = 0; p < a_depth.size(); ++p) {
    if (!std::isfinite(a_depth[p]) || !std::isfinite(b_depth[p])) continue;
    ++both;
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(a.rgba[4 * p + c]) - int(b.rgba[4 * p + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    off += worst > 2;
  }
  return {both ? sum / (3.0 * double(both)) : 0.0, both ? double(off) / double(both) : 0.0};
}

class RaytraceVsMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(RaytraceVsMesh, AgreeFromTheFourteenViews) {
  const std::string name = GetParam();
  const TriangleMesh mesh = loadMesh(corpusMeshPath(name, BOXCAST_CORPUS_CACHE));
  const Box box = mesh.bounds();
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kSide, kSide);
  const uint32_t mesh_index = renderer.addMesh(mesh);
  TracedScene traced;
  // renderMeshView's draw: the mesh at the origin in the ground truth's grey.
  TriangleMesh grey = mesh;
  grey.corner_colors.clear();
  grey.materials.clear();
  grey.triangle_materials.clear();
  traced.addObject({traced.addMesh(std::move(grey)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
  traced.commit();
  ProceduralSky sky;
  const TraceSettings settings;  // FrameInput's default light and clear colour
  double iou_min = 1.0, depth_max = 0.0, colour_max = 0.0, off_max = 0.0;
  for (const glm::vec3& view : fourteenViewDirections()) {
    const RenderedView raster = renderMeshView(renderer, box, view, mesh_index);
    const TracedImage image = traceImage(traced, sky, settings, raster.camera, kSide, kSide);
    const ColorImage rays{kSide, kSide, image.rgba};
    const ImageComparison c = compareImages(rays, image.view_depth, raster.color, raster.depth);
    const ColourAgreement colour = colourAgreement(rays, image.view_depth, raster.color, raster.depth);
    iou_min = std::min(iou_min, c.iou);
    depth_max = std::max(depth_max, c.median_depth_error / box.diagonal());
    colour_max = std::max(colour_max, colour.mean_abs);
    off_max = std::max(off_max, colour.off_by_more_than_two);
  }
  std::printf("%s, raytrace vs mesh, worst of 14 views at %u^2: IoU %.5f, median depth %.2e of the diagonal, "
              "colour mean |diff| %.3f levels, %.3f %% of pixels off by more than 2\n",
              name.c_str(), kSide, iou_min, depth_max, colour_max, 100.0 * off_max);
  // Seen: IoU 0.9995 (armadillo) and 0.9997 (camel), median depth under 2e-7 of the diagonal,
  // colour 0.02 levels, at most 0.03 % of the pixels off by more than two levels.
  EXPECT_GE(iou_min, 0.999);
  EXPECT_LE(depth_max, 1e-6);
  EXPECT_LE(colour_max, 0.1);
  EXPECT_LE(off_max, 0.001);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Corpus, RaytraceVsMesh, ::testing::Values("armadillo", "camel"));

int run(const std::string& args, const fs::path& dir) {
  const std::string cmd = "cd '" + dir.string() + "' && '" + BOXCAST_EXE + "' " + args + " > out.txt 2> err.txt";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

// The same through the command line: a pack's two ground truths, one rasterised and one traced.
TEST(RaytraceVsMeshCli, PackRendersOfBothModesAgree) {
  const fs::path dir = scratchFolder("raytrace_cli");
  const fs::path camel = corpusMeshPath("camel", BOXCAST_CORPUS_CACHE);
  ASSERT_EQ(run("bake '" + camel.string() + "' -o camel.pack --resolution 32 --cube-resolution 16", dir), 0);
  const std::string view = " --pack camel.pack --width 320 --height 240";  // the default eye
  ASSERT_EQ(run("render" + view + " --mode mesh --out mesh.png --depth-out mesh.exr", dir), 0);
  ASSERT_EQ(run("render" + view + " --mode raytrace --out rays.png --depth-out rays.exr", dir), 0);
  const RenderFiles mesh = readRenderFiles(dir / "mesh.png", dir / "mesh.exr");
  const RenderFiles rays = readRenderFiles(dir / "rays.png", dir / "rays.exr");
  const ImageComparison c = compareImages(rays.color, rays.depth, mesh.color, mesh.depth);
  const ColourAgreement colour = colourAgreement(rays.color, rays.depth, mesh.color, mesh.depth);
  std::printf("camel through the command line: IoU %.5f, median depth %.2e, colour mean |diff| %.3f levels\n", c.iou,
              c.median_depth_error, colour.mean_abs);
  EXPECT_GT(c.mesh_pixels, 2000u);
  EXPECT_GE(c.iou, 0.999);
  EXPECT_LE(c.median_depth_error, 1e-6 * loadMesh(camel).bounds().diagonal());
  EXPECT_LE(colour.mean_abs, 0.1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
