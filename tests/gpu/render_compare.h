// Helpers for the GPU tests: bake the analytic test shapes, render impostor and ground truth with
// the same camera, and compare them the way the issue states it (silhouette IoU, depth error);
// and the CPU reference, the shared ray-cast run on the CPU pixel by pixel, to hold the GPU to.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/pack.h"
#include "cpu_layer_texture.h"
#include "core/triangle_mesh.h"
#include "runtime/image_metrics.h"
#include "runtime/renderer.h"

namespace boxcast::test {

// The metrics themselves live in runtime/image_metrics.h (`boxcast bench accuracy` uses them too).
struct ViewComparison {
  double iou = 0.0;                 // |impostor ∩ mesh| / |impostor ∪ mesh| of alpha coverage
  double median_depth_error = 0.0;  // median |Δ view depth| over pixels both cover (world units)
  double p99_depth_error = 0.0;     // 99th percentile of the same
  double psnr = 0.0;                // colour PSNR (dB) over the pixels either covers
  size_t mesh_pixels = 0;
};

// The 6 exact axis directions (zero ray components) and the 8 diagonals; the camera that looks at
// the box centre from a direction (runtime/image_metrics.h).
using boxcast::cameraFor;
using boxcast::fourteenViewDirections;

ViewComparison compareViews(const ColorImage& impostor, const std::vector<float>& impostor_depth,
                            const ColorImage& mesh, const std::vector<float>& mesh_depth);

// One unrotated, unscaled instance of pack 0 at the origin, as the renderer draws it.
VisibleSet oneInstanceAtOrigin();

// A fresh folder under the system temp dir, removed by the caller if it wants.
std::filesystem::path scratchFolder(const std::string& name);

// What `render --out X.png --depth-out X.exr` wrote, read back: the colour, and the view depth.
struct RenderFiles {
  ColorImage color;
  std::vector<float> depth;
};
RenderFiles readRenderFiles(const std::filesystem::path& png, const std::filesystem::path& exr);
// `boxcast render dir/SCENE.json --mode MODE FLAGS` as a user runs it (validation on: an error
// fails the run, and the test), its frame read back. Each call writes files of its own in dir.
RenderFiles renderSceneFile(const std::filesystem::path& dir, const std::string& scene, const std::string& mode,
                            const std::string& flags = "");

// A view rendered and read back: its camera, colour and view depth.
struct RenderedView {
  Camera camera;
  ColorImage color;
  std::vector<float> depth;
};

// Pack 0 of `renderer` as one instance at the origin (oneInstanceAtOrigin), seen from direction
// `view` (cameraFor(box, view)).
RenderedView renderImpostorView(Renderer& renderer, const Box& box, glm::vec3 view);

// Mesh `mesh_index` of `renderer` at the origin, in the ground truth's grey (0.75), seen as
// renderImpostorView sees the pack.
// `tint`: groundTruthTint(mesh) (core/triangle_mesh.h); the default is a mesh without colour's.
RenderedView renderMeshView(Renderer& renderer, const Box& box, glm::vec3 view, uint32_t mesh_index,
                            glm::vec3 tint = glm::vec3(kDefaultAlbedo));

// ---- The analytic shapes held to the mesh ground truth

// By index: 0 sphere, 1 cube, 2 torus.
inline constexpr const char* kShapeNames[] = {"sphere", "cube", "torus"};
TriangleMesh shapeMesh(int index);

// "sphere_planar", "torus_cube": a (shape, representation) case, for test and folder names.
std::string shapeCaseName(int index, Representation representation);

// Shape `index` written to DIR/NAME.obj and baked from that file the way a user's mesh is, at 256
// texels, planar layers only or the cube map only; `mesh` is the OBJ loaded back (what `render
// --mode mesh` draws).
struct BakedShape {
  Pack pack;
  TriangleMesh mesh;
};
BakedShape bakeShapeFromObj(int index, Representation representation, const std::filesystem::path& dir);

// ---- The CPU reference (the shared ray-cast of shaders/shared/raycast.h, on the CPU)

// The torus the CPU reference tests bake into DIR/pack: planar layers at 128 texels, or the cube
// map alone at 96.
Pack bakeReferenceTorus(const std::filesystem::path& dir, Representation representation);

// The GPU samples half floats: the very same texel values for the CPU. Layers first..first+3 (an
// 8-layer pack's second texture from 4).
std::vector<glm::vec4> halfTexels(const PlanarLayers& layers, int first = 0);

// A cube-map pack as castCubeImpostor* takes it: the faces' texels as the GPU samples them (half
// floats), the shader's view of them, and the cube map's centre and scale in box coordinates.
struct CubeReference {
  std::vector<std::vector<glm::vec4>> faces;  // halfTexels of each face
  shader::CubeLayerTexture texture;           // points into `faces`
  glm::vec3 centre{0.0f};                     // the cube map's centre, box coordinates
  glm::vec3 scale{1.0f};                      // box size / cube map radius
  CubeReference() = default;
  CubeReference(CubeReference&&) = default;  // moved, `faces` keeps its storage: `texture` holds
  CubeReference(const CubeReference&) = delete;
};
CubeReference cubeReference(const Pack& pack);  // pack.cube is baked

// The shared ray-cast of a representation from the eye to the ray's back-face point (both in box
// coordinates), with the near plane's t: whether it hit, and the t of the depth it writes (0 = eye,
// 1 = back).
using BoxCast = std::function<bool(glm::vec3 eye_box, glm::vec3 back_box, float t_near, float& t)>;

struct CpuImage {
  std::vector<bool> hit;
  std::vector<float> depth;  // view depth, world units
};

// Casts the ray of every pixel centre exactly as the rasteriser + impostor shader do: through the
// box to its exit (the back-face point), confined to the volume's sphere (core/volume_sphere.h)
// as the shader confines it for search `method` (shared/raycast.h, confineToSphere), then `cast`.
CpuImage castOnCpu(const Pack& pack, Representation representation, int method, const Camera& camera, uint32_t width,
                   uint32_t height, const BoxCast& cast);

// The size of expectGpuMatchesCpu's images, and the pixel angle (camera.h, pixelAngle) of their
// cameras, for the CPU casts of a method with a screen bound (texel+secant).
inline constexpr uint32_t kReferenceWidth = 160, kReferenceHeight = 120;
float referencePixelAngle(const Pack& pack);

// Renders `pack` (one instance at the origin, 160x120, `variant`) from four views and holds the GPU
// image to the CPU cast of every pixel: coverage disagrees on at most 0.2 % of the pixels either
// covers (more than 1000), depth within 1e-5 (median) and 1e-4 (99th percentile) of the box
// diagonal. The trace and the printed line name the variant's search method.
void expectGpuMatchesCpu(VulkanContext& ctx, const ImpostorVariant& variant, const Pack& pack,
                         Representation representation, const BoxCast& cast);

// expectGpuMatchesCpu for each of `variants`, in one VulkanContext with the validation layers on,
// which must report no error. `cast(variant, eye_box, back_box, t_near)` runs the representation's
// shared cast for that variant and returns its hit (.hit, and .surface_t, the depth written).
template <typename Cast>
void expectVariantsMatchCpu(const Pack& pack, Representation representation,
                            const std::vector<ImpostorVariant>& variants, const Cast& cast) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  for (const ImpostorVariant& variant : variants)
    expectGpuMatchesCpu(ctx, variant, pack, representation,
                        [&](glm::vec3 eye_box, glm::vec3 back_box, float t_near, float& t) {
                          const auto hit = cast(variant, eye_box, back_box, t_near);
                          t = hit.surface_t;
                          return hit.hit;
                        });
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

}  // namespace boxcast::test
