#include "render_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

#include <glm/gtc/packing.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/mesh_loader.h"
#include "core/image_codec.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"
#include "core/volume_sphere.h"
#include "raycast.h"

namespace boxcast::test {

ViewComparison compareViews(const ColorImage& impostor, const std::vector<float>& impostor_depth,
                            const ColorImage& mesh, const std::vector<float>& mesh_depth) {
  const ImageComparison c = compareImages(impostor, impostor_depth, mesh, mesh_depth);
  ViewComparison r;
  r.iou = c.iou;
  r.median_depth_error = c.median_depth_error;
  r.p99_depth_error = c.p99_depth_error;
  r.psnr = c.psnr;
  r.mesh_pixels = c.mesh_pixels;
  return r;
}

VisibleSet oneInstanceAtOrigin() {
  VisibleSet one;
  one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)});
  one.pack_offsets = {0, 1};
  return one;
}

RenderFiles renderSceneFile(const std::filesystem::path& dir, const std::string& scene, const std::string& mode,
                            const std::string& flags) {
  static int run = 0;
  const std::string out = scene + "_" + mode + "_" + std::to_string(run++);
  const std::string cmd = "cd '" + dir.string() + "' && BOXCAST_VALIDATION=1 '" + BOXCAST_EXE + "' render " + scene +
                          ".json --mode " + mode + " " + flags + " --out " + out + ".png --depth-out " + out +
                          ".exr > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return readRenderFiles(dir / (out + ".png"), dir / (out + ".exr"));
}

RenderFiles readRenderFiles(const std::filesystem::path& png, const std::filesystem::path& exr) {
  RenderFiles r;
  auto color = openImage(png, "cannot read the frame");
  r.color.width = uint32_t(color->format().width);
  r.color.height = uint32_t(color->format().height);
  std::vector<float> rgba(size_t(r.color.width) * r.color.height * 4);
  readImagePixels(*color, png, 4, rgba.data(), "cannot read the frame");
  for (float v : rgba) r.color.rgba.push_back(uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)));
  auto depth = openImage(exr, "cannot read the depth");
  r.depth.resize(size_t(r.color.width) * r.color.height);
  readImagePixels(*depth, exr, 1, r.depth.data(), "cannot read the depth");
  return r;
}

std::filesystem::path scratchFolder(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("boxcast_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

RenderedView renderImpostorView(Renderer& renderer, const Box& box, glm::vec3 view) {
  const VisibleSet one = oneInstanceAtOrigin();
  FrameInput frame;
  frame.camera = cameraFor(box, view);
  frame.impostors = &one;
  renderer.render(frame);
  return {frame.camera, renderer.readColor(), renderer.readViewDepth()};
}

RenderedView renderMeshView(Renderer& renderer, const Box& box, glm::vec3 view, uint32_t mesh_index, glm::vec3 tint) {
  FrameInput frame;
  frame.camera = cameraFor(box, view);
  frame.meshes = {{mesh_index, glm::mat4(1.0f), tint}};
  renderer.render(frame);
  return {frame.camera, renderer.readColor(), renderer.readViewDepth()};
}

TriangleMesh shapeMesh(int index) {
  switch (index) {
    case 0: return makeSphere(1.0f, 96);
    case 1: return makeCube(1.5f);
    default: return makeTorus(1.0f, 0.4f, 96, 48);
  }
}

std::string shapeCaseName(int index, Representation representation) {
  return std::string(kShapeNames[index]) + (representation == Representation::cube ? "_cube" : "_planar");
}

BakedShape bakeShapeFromObj(int index, Representation representation, const std::filesystem::path& dir) {
  const bool cube = representation == Representation::cube;
  const auto obj = dir / (std::string(kShapeNames[index]) + ".obj");
  writeObj(shapeMesh(index), obj);
  BakeSettings settings;
  settings.planar.resolution = 256;
  settings.cube_resolution = 256;
  settings.bake_planar = !cube;
  settings.bake_cube = cube;
  settings.report = false;
  Pack pack = bakePackFromSource({obj, ""}, dir / "pack", settings);
  return {std::move(pack), loadMesh(obj)};
}

Pack bakeReferenceTorus(const std::filesystem::path& dir, Representation representation) {
  if (representation == Representation::cube) {
    BakeSettings settings;
    settings.bake_planar = false;
    settings.cube_resolution = 96;
    settings.report = false;
    return bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "pack", settings);
  }
  PlanarBakeSettings settings;
  settings.resolution = 128;
  return bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "pack", settings);
}

std::vector<glm::vec4> halfTexels(const PlanarLayers& layers, int first) {
  std::vector<glm::vec4> texels(layers.texelCount());
  for (size_t t = 0; t < texels.size(); ++t)
    texels[t] = glm::unpackHalf4x16(
        glm::packHalf4x16(glm::make_vec4(&layers.depth[t * size_t(layers.layer_count) + size_t(first)])));
  return texels;
}

CubeReference cubeReference(const Pack& pack) {
  CubeReference r;
  for (int f = 0; f < 6; ++f) r.faces.push_back(halfTexels(pack.cube->faces[size_t(f)]));
  for (int f = 0; f < 6; ++f)
    r.texture.faces[f] = {pack.cube->faces[size_t(f)].resolution, pack.cube->faces[size_t(f)].resolution,
                          r.faces[size_t(f)].data()};
  const Box& box = pack.manifest.box;
  r.centre = box.toUnit(pack.cube->centre);
  r.scale = box.size() / pack.cube->radius;
  return r;
}

CpuImage castOnCpu(const Pack& pack, Representation representation, int method, const Camera& camera, uint32_t width,
                   uint32_t height, const BoxCast& cast) {
  CpuImage img{std::vector<bool>(size_t(width) * height), std::vector<float>(size_t(width) * height, INFINITY)};
  const Box& box = pack.manifest.box;
  const VolumeSphere volume =
      representation == Representation::cube ? cubeVolumeSphere(*pack.cube) : planarVolumeSphere(pack.planar, box);
  const glm::vec4 sphere(volume.centre, volume.radius);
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
      glm::vec2 span = shader::sphereSpan(eye_box, dir_box, box.min, box.size(), sphere) / t_out;
      float end = 1.0f;
      if (!shader::confineToSphere(method, span, end)) continue;
      const float t_end = t_out * end;  // (the samples before the sphere are skipped: the same hit)
      float hit_t = 0.0f;
      if (!cast(eye_box, eye_box + t_end * dir_box, camera.near_plane / t_end, hit_t)) continue;
      img.hit[y * width + x] = true;
      img.depth[y * width + x] = hit_t * t_end;
    }
  return img;
}

float referencePixelAngle(const Pack& pack) {
  return pixelAngle(cameraFor(pack.manifest.box, glm::vec3(0, 0, 1)), kReferenceHeight);
}

void expectGpuMatchesCpu(VulkanContext& ctx, const ImpostorVariant& variant, const Pack& pack,
                         Representation representation, const BoxCast& cast) {
  const uint32_t w = kReferenceWidth, h = kReferenceHeight;
  Renderer renderer(ctx, w, h, variant);
  renderer.addPack(pack, glm::vec3(1.0f), representation);
  const char* method = searchMethodName(variant.search);
  for (const glm::vec3& view : {glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0.3f, 0.8f, 0.5f),
                                glm::vec3(-0.6f, -0.2f, 0.7f)}) {
    const RenderedView gpu = renderImpostorView(renderer, pack.manifest.box, view);
    const CpuImage cpu = castOnCpu(pack, representation, int(variant.search), gpu.camera, w, h, cast);
    size_t disagree = 0, covered = 0, gpu_only = 0;
    std::vector<double> errors;
    for (size_t p = 0; p < cpu.hit.size(); ++p) {
      const bool g = gpu.color.rgba[p * 4 + 3] > 0;
      covered += g || cpu.hit[p];
      disagree += g != cpu.hit[p];
      gpu_only += g && !cpu.hit[p];
      if (g && cpu.hit[p]) errors.push_back(std::abs(double(gpu.depth[p]) - cpu.depth[p]));
    }
    ASSERT_GT(covered, 1000u);
    std::sort(errors.begin(), errors.end());
    const double diag = pack.manifest.box.diagonal();
    const double median = errors[errors.size() / 2] / diag;
    const double p99 = errors[errors.size() * 99 / 100] / diag;
    SCOPED_TRACE(testing::Message() << method << ", view (" << view.x << ", " << view.y << ", " << view.z << ")");
    std::printf("%-16s view (%.1f, %.1f, %.1f): coverage disagrees on %zu of %zu px (%zu GPU only), depth median "
                "%.2e, p99 %.2e of the diagonal\n",
                method, view.x, view.y, view.z, disagree, covered, gpu_only, median, p99);
    EXPECT_LE(double(disagree), 0.002 * double(covered));
    EXPECT_LE(median, 1e-5);
    EXPECT_LE(p99, 1e-4);
  }
}

}  // namespace boxcast::test
