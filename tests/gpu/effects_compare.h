// What the impostor effects' tests share (tests/gpu/test_effects.cpp, test_optics.cpp): one
// instance of a pack rendered by the impostor pass, the same scene traced by the CPU ray tracer of
// the mesh, and the measures that compare the two images.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "raytrace/environment.h"
#include "raytrace/ray_tracer.h"
#include "runtime/environment_map.h"
#include "render_compare.h"
#include "runtime/vk_context.h"

namespace boxcast::test {

constexpr uint32_t kSide = 256;

// A colour image and its view depth (what `render --out --depth-out` writes, read back alike).
using Images = RenderFiles;

// One instance of `pack` at the origin seen by `camera` under `light`; small_radius_px past the
// instance's size sends it through the small-instance pass instead of the box pass; `environment`
// in place of the procedural sky.
inline Images renderImpostor(VulkanContext& ctx, const Pack& pack, Representation representation,
                      const ImpostorVariant& variant, const Camera& camera, const Light& light,
                      const Material& material = {}, float small_radius_px = 0.0f,
                      const EnvironmentCube* environment = nullptr) {
  Renderer renderer(ctx, kSide, kSide, variant);
  if (environment) renderer.setEnvironment(*environment);
  renderer.setSmallInstanceRadius(small_radius_px);
  renderer.setPackMaterial(renderer.addPack(pack, glm::vec3(1.0f), representation), material);
  const VisibleSet one = oneInstanceAtOrigin();
  FrameInput frame;
  frame.camera = camera;
  frame.light = light;
  frame.impostors = &one;
  renderer.render(frame);
  return {renderer.readColor(), renderer.readViewDepth()};
}

inline Images trace(const TriangleMesh& mesh, const Camera& camera, const Light& light, const TracedEffects& effects,
             const Material& material = {}, const Environment& environment = ProceduralSky{}) {
  TracedScene scene;
  scene.addObject({scene.addMesh(mesh), glm::mat4(1.0f), glm::vec3(1.0f), material});
  scene.commit();
  TraceSettings settings;
  settings.light = light;
  settings.effects = effects;
  const TracedImage image = traceImage(scene, environment, settings, camera, kSide, kSide);
  return {{kSide, kSide, image.rgba}, image.view_depth};
}

// The options of every effects test's context: validation on (each test counts its errors).
inline ContextOptions validationOn() {
  ContextOptions options;
  options.validation = true;
  return options;
}

inline BakeSettings bakeSettings(Representation representation) {
  BakeSettings settings;
  settings.planar.resolution = 256;
  settings.cube_resolution = 256;
  settings.bake_planar = representation != Representation::cube;
  settings.bake_cube = representation == Representation::cube;
  settings.report = false;
  return settings;
}

inline std::string representationName(const ::testing::TestParamInfo<Representation>& p) {
  return p.param == Representation::cube ? "cube" : "planar";
}

// Pixels of `image` with no background within `margin` pixels: away from the silhouette, where a
// hit on a grazing ray stands a little off the mesh's surface in either renderer.
inline std::vector<bool> interior(const Images& image, int margin) {
  std::vector<bool> inner(image.depth.size(), false);
  for (int y = 0; y < int(kSide); ++y)
    for (int x = 0; x < int(kSide); ++x) {
      bool all = true;
      for (int dy = -margin; dy <= margin && all; ++dy)
        for (int dx = -margin; dx <= margin && all; ++dx) {
          const int u = x + dx, v = y + dy;
          all = u >= 0 && v >= 0 && u < int(kSide) && v < int(kSide) && std::isfinite(image.depth[size_t(v) * kSide + u]);
        }
      inner[size_t(y) * kSide + x] = all;
    }
  return inner;
}

// Colour over the pixels both cover: the mean |difference| per channel, 8-bit levels.
inline double meanColourError(const Images& a, const Images& b) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t p = 0; p < a.depth.size(); ++p) {
    if (!std::isfinite(a.depth[p]) || !std::isfinite(b.depth[p])) continue;
    for (int c = 0; c < 3; ++c) sum += std::abs(int(a.color.rgba[4 * p + c]) - int(b.color.rgba[4 * p + c]));
    n += 3;
  }
  return n ? sum / double(n) : 0.0;
}

// A pixel counts as shadowed when the light's part it loses is more than this many 8-bit levels
// over its three channels: below it a surface is turned so far from the light that it loses little
// either way, and the two renderers' normals (baked and filtered, or interpolated) tell it apart.
inline constexpr int kShadowLevels = 24;


// Pixels that both images cover and that the shadowed one shows darker by more than kShadowLevels.
inline std::vector<bool> shadowMask(const Images& lit, const Images& shadowed) {
  std::vector<bool> mask(lit.depth.size(), false);
  for (size_t p = 0; p < mask.size(); ++p) {
    if (!std::isfinite(lit.depth[p]) || !std::isfinite(shadowed.depth[p])) continue;
    int lost = 0;
    for (int c = 0; c < 3; ++c) lost += int(lit.color.rgba[4 * p + c]) - int(shadowed.color.rgba[4 * p + c]);
    mask[p] = lost > kShadowLevels;
  }
  return mask;
}

inline size_t countOf(const std::vector<bool>& mask) { return size_t(std::count(mask.begin(), mask.end(), true)); }

inline double maskIou(const std::vector<bool>& a, const std::vector<bool>& b) {
  size_t both = 0, either = 0;
  for (size_t p = 0; p < a.size(); ++p) {
    both += a[p] && b[p];
    either += a[p] || b[p];
  }
  return either ? double(both) / double(either) : 1.0;
}

// The share of a's shadowed pixels that have one of b's within `radius` pixels (a square about
// it) in images `width` wide: on a real mesh the shadows are thin and a shadow edge one pixel off
// costs the strict IoU a lot.
inline double nearMatched(const std::vector<bool>& a, const std::vector<bool>& b, int width, int radius = 1) {
  const int height = int(a.size()) / width;
  size_t n = 0, matched = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!a[size_t(y) * width + x]) continue;
      ++n;
      bool near = false;
      for (int dy = -radius; dy <= radius && !near; ++dy)
        for (int dx = -radius; dx <= radius && !near; ++dx) {
          const int u = x + dx, v = y + dy;
          near = u >= 0 && v >= 0 && u < width && v < height && b[size_t(v) * width + u];
        }
      matched += near;
    }
  return n ? double(matched) / double(n) : 1.0;
}

// The torus of `torus` wobbling through four frames in an atlas, baked for `representation`
// into dir / "pack" (the animated cases of both effects tests).
inline Pack bakeWobblingTorus(const TriangleMesh& torus, Representation representation, const std::filesystem::path& dir) {
  BakeSettings settings = bakeSettings(representation);
  settings.deform = Deformation::kWobble;
  settings.frame_count = 4;
  return bakePackFromMesh(torus, "torus", dir / "pack", settings);
}

}  // namespace boxcast::test
