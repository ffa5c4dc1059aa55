// Every search method (runtime/pipelines.h, SearchMethod) on lavapipe, validation on:
//   * against the mesh ground truth: sphere, cube and torus, planar layers and cube map, 14 views,
//     held to the Shapes bar of test_impostor_vs_mesh.cpp (IoU >= 0.98, median depth error <= 1 %
//     of the diagonal) and, for the 99th percentile, to a bound derived from linear + binary's own;
//   * against the CPU reference of the same shared header (as test_cpu_reference.cpp does for the
//     default): per pixel coverage and depth, so the GPU really runs each method and, for the skip,
//     really reads the pyramid uploaded as mip levels 1.. of the depth image.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/packing.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/mesh_loader.h"
#include "core/mesh_writer.h"
#include "cube_raycast.h"
#include "demo_scenes/shapes.h"
#include "raycast.h"
#include "render_compare.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

// The budget each method is held to the bar with: Risser's 10 + 8 for the linear methods; the
// skip walks at most 48 steps (pyramid fetches and cells solved) before it falls back to marching.
ImpostorVariant variantFor(SearchMethod m) {
  ImpostorVariant v;
  v.search = m;
  if (m == SearchMethod::minmax_skip) {
    v.linear_steps = 48;
    v.refine_steps = 6;
  }
  return v;
}

constexpr const char* kShapeNames[] = {"sphere", "cube", "torus"};

TriangleMesh shapeMesh(int index) {
  switch (index) {
    case 0: return makeSphere(1.0f, 96);
    case 1: return makeCube(1.5f);
    default: return makeTorus(1.0f, 0.4f, 96, 48);
  }
}

class SearchVsMesh : public ::testing::TestWithParam<std::tuple<int, Representation>> {};

TEST_P(SearchVsMesh, EveryMethodMatchesTheGroundTruthFrom14Directions) {
  const auto [shape_index, representation] = GetParam();
  const bool cube = representation == Representation::cube;
  const std::string name = kShapeNames[shape_index];
  const auto dir = scratchFolder("search_" + name + (cube ? "_cube" : "_planar"));
  const auto obj = dir / (name + ".obj");
  writeObj(shapeMesh(shape_index), obj);
  BakeSettings settings;
  settings.planar.resolution = 256;
  settings.cube_resolution = 256;
  settings.bake_planar = !cube;
  settings.bake_cube = cube;
  settings.report = false;
  const Pack pack = bakePackFromSource({obj, ""}, dir / "pack", settings);
  const TriangleMesh mesh = loadMesh(obj);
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
      FrameInput frame;
      frame.camera = cameraFor(pack.manifest.box, view);
      frame.meshes = {{mesh_index, glm::mat4(1.0f), glm::vec3(0.75f)}};
      renderer.render(frame);
      mesh_color.push_back(renderer.readColor());
      mesh_depth.push_back(renderer.readViewDepth());
    }
  }
  const VisibleSet one = oneInstanceAtOrigin();
  double reference_p99 = 0.0;  // linear + binary's worst per-view p99, the first method run
  for (SearchMethod method : kSearchMethods) {
    SCOPED_TRACE(testing::Message() << name << (cube ? " cube map, " : " planar, ") << searchMethodName(method));
    Renderer renderer(ctx, 256, 256, variantFor(method));
    renderer.addPack(pack, glm::vec3(1.0f), representation);
    double worst_iou = 1.0, worst_median = 0.0, worst_p99 = 0.0;
    for (size_t v = 0; v < views.size(); ++v) {
      FrameInput frame;
      frame.camera = cameraFor(pack.manifest.box, views[v]);
      frame.impostors = &one;
      renderer.render(frame);
      const ViewComparison c =
          compareViews(renderer.readColor(), renderer.readViewDepth(), mesh_color[v], mesh_depth[v]);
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
                           return std::string(kShapeNames[std::get<0>(param_info.param)]) +
                                  (std::get<1>(param_info.param) == Representation::cube ? "_cube" : "_planar");
                         });

// --- GPU against the CPU reference, per method -------------------------------------------------

struct CpuImage {
  std::vector<bool> hit;
  std::vector<float> depth;
};

// As in test_cpu_reference.cpp: each pixel centre's ray through the box to its back-face point,
// then the shared cast.
template <typename Cast>
CpuImage castOnCpu(const Pack& pack, const Camera& camera, uint32_t width, uint32_t height, const Cast& cast) {
  CpuImage img{std::vector<bool>(size_t(width) * height), std::vector<float>(size_t(width) * height, INFINITY)};
  const Box& box = pack.manifest.box;
  const glm::mat4 to_world = glm::inverse(camera.view());
  const float f = 1.0f / std::tan(glm::radians(camera.fov_y_degrees) * 0.5f);
  const float aspect = float(width) / float(height);
  const glm::vec3 eye_box = box.toUnit(camera.eye);
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const float nx = (float(x) + 0.5f) / float(width) * 2.0f - 1.0f;
      const float ny = (float(y) + 0.5f) / float(height) * 2.0f - 1.0f;
      const glm::vec3 dir_view(nx * aspect / f, -ny / f, -1.0f);
      const glm::vec3 dir_box = glm::vec3(to_world * glm::vec4(dir_view, 0.0f)) / box.size();
      const float t_in = shader::boxEntryT(eye_box, dir_box);
      const float t_out = shader::boxExitT(eye_box, dir_box);
      if (!(t_out > t_in)) continue;
      float hit_t = 0.0f;
      if (!cast(eye_box, eye_box + t_out * dir_box, camera.near_plane / t_out, hit_t)) continue;
      img.hit[y * width + x] = true;
      img.depth[y * width + x] = hit_t * t_out;
    }
  return img;
}

std::vector<glm::vec4> halfTexels(const PlanarLayers& layers) {
  std::vector<glm::vec4> texels(layers.texelCount());
  for (size_t t = 0; t < texels.size(); ++t)
    texels[t] = glm::unpackHalf4x16(glm::packHalf4x16(glm::make_vec4(&layers.depth[t * size_t(layers.layer_count)])));
  return texels;
}

template <typename Cast>
void expectGpuMatchesCpu(VulkanContext& ctx, const Pack& pack, Representation representation, SearchMethod method,
                         const Cast& cast) {
  const uint32_t w = 160, h = 120;
  Renderer renderer(ctx, w, h, variantFor(method));
  renderer.addPack(pack, glm::vec3(1.0f), representation);
  const VisibleSet one = oneInstanceAtOrigin();
  for (const glm::vec3& view : {glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0.3f, 0.8f, 0.5f),
                                glm::vec3(-0.6f, -0.2f, 0.7f)}) {
    FrameInput frame;
    frame.camera = cameraFor(pack.manifest.box, view);
    frame.impostors = &one;
    renderer.render(frame);
    const ColorImage gpu = renderer.readColor();
    const std::vector<float> gpu_depth = renderer.readViewDepth();
    const CpuImage cpu = castOnCpu(pack, frame.camera, w, h, cast);
    size_t disagree = 0, covered = 0, gpu_only = 0;
    std::vector<double> errors;
    for (size_t p = 0; p < cpu.hit.size(); ++p) {
      const bool g = gpu.rgba[p * 4 + 3] > 0;
      covered += g || cpu.hit[p];
      disagree += g != cpu.hit[p];
      gpu_only += g && !cpu.hit[p];
      if (g && cpu.hit[p]) errors.push_back(std::abs(double(gpu_depth[p]) - cpu.depth[p]));
    }
    ASSERT_GT(covered, 1000u);
    std::sort(errors.begin(), errors.end());
    const double diag = pack.manifest.box.diagonal();
    const double median = errors[errors.size() / 2] / diag;
    const double p99 = errors[errors.size() * 99 / 100] / diag;
    SCOPED_TRACE(testing::Message() << searchMethodName(method) << ", view (" << view.x << ", " << view.y << ", "
                                    << view.z << ")");
    std::printf("%-16s view (%.1f, %.1f, %.1f): coverage disagrees on %zu of %zu px (%zu GPU only), depth median "
                "%.2e, p99 %.2e\n",
                searchMethodName(method), view.x, view.y, view.z, disagree, covered, gpu_only, median, p99);
    EXPECT_LE(double(disagree), 0.002 * double(covered));
    EXPECT_LE(median, 1e-5);
    EXPECT_LE(p99, 1e-4);
  }
}

TEST(SearchMethodsCpuReference, GpuPlanarAgreesWithTheSharedRaycastForEveryMethod) {
  const auto dir = scratchFolder("search_cpu_reference");
  PlanarBakeSettings settings;
  settings.resolution = 128;
  const Pack pack = bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "pack", settings);
  const std::vector<glm::vec4> texels = halfTexels(pack.planar);
  const shader::LayerTexture tex{pack.planar.resolution, pack.planar.resolution, texels.data()};
  const shader::LayerPyramid pyramid = shader::buildLayerPyramid(tex);
  ASSERT_EQ(shader::pyramidLevels(pyramid), 8);  // 128 .. 1
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  for (SearchMethod method : kSearchMethods) {
    const ImpostorVariant v = variantFor(method);
    expectGpuMatchesCpu(ctx, pack, Representation::planar, method,
                        [&](glm::vec3 eye, glm::vec3 back, float t_near, float& t) {
                          const shader::PlanarHit hit = shader::castPlanarImpostorSearch(
                              tex, pyramid, glm::vec4(1, 1, 0, 0), eye, back, t_near, pack.planar.axis, int(method),
                              v.linear_steps, v.refine_steps);
                          t = hit.t;
                          return hit.hit;
                        });
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

TEST(SearchMethodsCpuReference, GpuCubeMapAgreesWithTheSharedRaycastForEveryMethod) {
  const auto dir = scratchFolder("search_cpu_reference_cube");
  BakeSettings settings;
  settings.bake_planar = false;
  settings.cube_resolution = 96;
  settings.report = false;
  const Pack pack = bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "pack", settings);
  ASSERT_TRUE(pack.cube.has_value());
  std::vector<std::vector<glm::vec4>> faces;
  shader::CubeLayerTexture cube;
  for (int f = 0; f < 6; ++f) faces.push_back(halfTexels(pack.cube->faces[size_t(f)]));
  for (int f = 0; f < 6; ++f)
    cube.faces[f] = {pack.cube->faces[size_t(f)].resolution, pack.cube->faces[size_t(f)].resolution,
                     faces[size_t(f)].data()};
  const Box& box = pack.manifest.box;
  const glm::vec3 centre = box.toUnit(pack.cube->centre);
  const glm::vec3 scale = box.size() / pack.cube->radius;
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  for (SearchMethod method : kSearchMethods) {
    const ImpostorVariant v = variantFor(method);
    expectGpuMatchesCpu(ctx, pack, Representation::cube, method,
                        [&](glm::vec3 eye, glm::vec3 back, float t_near, float& t) {
                          const shader::CubeHit hit = shader::castCubeImpostorSearch(
                              cube, glm::vec4(1, 1, 0, 0), centre, scale, eye, back, t_near, int(method),
                              v.linear_steps, v.refine_steps);
                          t = hit.t;
                          return hit.hit;
                        });
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
