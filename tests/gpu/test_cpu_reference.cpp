// The CPU reference and the GPU run the same ray-cast (shaders/shared/raycast.h). Here the CPU
// casts every pixel's ray through that header and the lavapipe image must agree with it.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/packing.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"
#include "cube_raycast.h"
#include "raycast.h"
#include "render_compare.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

struct CpuImage {
  std::vector<bool> hit;
  std::vector<float> depth;  // view depth, world units
};

// Casts the ray of every pixel centre exactly as the rasteriser + impostor shader do: through the
// box to its exit (the back-face point), then `cast(eye_box, back_box, t_near)` (the shared
// ray-cast of the representation), which returns whether it hit and at which t.
template <typename Cast>
CpuImage castOnCpu(const Pack& pack, const Camera& camera, uint32_t width, uint32_t height,
                   const Cast& cast) {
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
      // One unit of t is one unit of view depth.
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

// The GPU samples half floats: give the CPU the very same texel values.
std::vector<glm::vec4> halfTexels(const PlanarLayers& layers) {
  std::vector<glm::vec4> texels(size_t(layers.resolution) * layers.resolution);
  for (size_t t = 0; t < texels.size(); ++t)
    texels[t] = glm::unpackHalf4x16(glm::packHalf4x16(glm::make_vec4(&layers.depth[t * size_t(layers.layer_count)])));
  return texels;
}

// Renders `pack` from four views and holds the GPU image to the CPU cast of every pixel.
template <typename Cast>
void expectGpuMatchesCpu(const Pack& pack, Representation representation, const Cast& cast) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  const uint32_t w = 160, h = 120;
  Renderer renderer(ctx, w, h);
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
    size_t disagree = 0, covered = 0;
    std::vector<double> errors;
    for (size_t p = 0; p < cpu.hit.size(); ++p) {
      const bool g = gpu.rgba[p * 4 + 3] > 0;
      covered += g || cpu.hit[p];
      disagree += g != cpu.hit[p];
      if (g && cpu.hit[p]) errors.push_back(std::abs(double(gpu_depth[p]) - cpu.depth[p]));
    }
    ASSERT_GT(covered, 1000u);
    std::sort(errors.begin(), errors.end());
    const double diag = pack.manifest.box.diagonal();
    const double median = errors[errors.size() / 2] / diag;
    const double p99 = errors[errors.size() * 99 / 100] / diag;
    SCOPED_TRACE(testing::Message() << "view (" << view.x << ", " << view.y << ", " << view.z << ")");
    std::printf("view (%.1f, %.1f, %.1f): coverage disagrees on %zu of %zu px, depth median %.2e, "
                "p99 %.2e of the diagonal\n", view.x, view.y, view.z, disagree, covered, median, p99);
    EXPECT_LE(double(disagree), 0.002 * double(covered));
    EXPECT_LE(median, 1e-5);
    EXPECT_LE(p99, 1e-4);
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

TEST(CpuReference, GpuImpostorAgreesWithTheSharedRaycastOnTheCpu) {
  const auto dir = scratchFolder("cpu_reference");
  PlanarBakeSettings settings;
  settings.resolution = 128;
  const Pack pack = bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "pack", settings);
  const std::vector<glm::vec4> texels = halfTexels(pack.planar);
  const shader::LayerTexture tex{pack.planar.resolution, pack.planar.resolution, texels.data()};
  expectGpuMatchesCpu(pack, Representation::planar,
                      [&](glm::vec3 eye, glm::vec3 back, float t_near, float& t) {
                        const shader::PlanarHit hit = shader::castPlanarImpostor(
                            tex, eye, back, t_near, pack.planar.axis, 10, 8);
                        t = hit.t;
                        return hit.hit;
                      });
}

TEST(CpuReference, GpuCubeMapImpostorAgreesWithTheSharedRaycastOnTheCpu) {
  const auto dir = scratchFolder("cpu_reference_cube");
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
  expectGpuMatchesCpu(pack, Representation::cube,
                      [&](glm::vec3 eye, glm::vec3 back, float t_near, float& t) {
                        const shader::CubeHit hit = shader::castCubeImpostor(
                            cube, glm::vec4(1, 1, 0, 0), centre, scale, eye, back, t_near, 10, 8);
                        t = hit.t;
                        return hit.hit;
                      });
}

}  // namespace
}  // namespace boxcast::test
