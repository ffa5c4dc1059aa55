// `render --mode raytrace`: the CPU ray tracer of the mesh itself, the ground truth the impostor
// effects are held to (DESIGN.md, "Accuracy on real meshes"). It sees what `render --mode mesh`
// rasterises, with the same camera rays (pixel centres, the near plane), the same Blinn-Phong
// (shaders/shared/shading.h) and the same background, so that with no effect on the two agree up
// to raster-versus-ray differences. The effects add rays (Whitted, "An Improved Illumination
// Model for Shaded Display", 1980): a shadow ray toward the light (`shadows`: onto other objects;
// `self-shadowing`: an object onto itself), mirror reflection weighted by Schlick's Fresnel
// (`reflection`), refraction into and out of a closed mesh by Snell's law with total internal
// reflection (`refraction`), and Beer-Lambert attenuation over the path inside (`absorption`).
// Reflection, refraction and absorption apply to objects with a material (a scene's packs); the
// rest (a scene's polygon meshes) stay opaque and only cast and receive shadows.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "raytrace/environment.h"
#include "raytrace/traced_scene.h"
#include "scene/camera.h"

namespace boxcast {

struct TracedEffects {
  bool self_shadowing = false, shadows = false, reflection = false, refraction = false, absorption = false;
};

struct TraceSettings {
  Light light;
  glm::vec4 background{0.0f};  // what a camera ray that hits nothing shows (alpha included)
  TracedEffects effects;
  // Surfaces a path may meet after the camera ray's; past them a ray outside sees the
  // environment and a ray inside a volume is absorbed.
  int max_bounces = 16;
  unsigned threads = 0;  // 0: one per hardware thread (core/thread_pool.h)
};

// The ray through pixel (x, y)'s centre (row 0 at the top), as the rasteriser samples it: unit
// direction, starting at the near plane (t_near), and the view depth per unit of t.
struct CameraRay {
  glm::vec3 origin{0.0f}, direction{0.0f};
  float t_near = 0.0f;
  float depth_per_t = 1.0f;
};
CameraRay cameraRay(const Camera& camera, uint32_t width, uint32_t height, uint32_t x, uint32_t y);

// The radiance arriving along o + t d (d unit) from t >= t_near, after `bounces` surfaces.
glm::vec3 traceRadiance(const TracedScene& scene, const Environment& environment, const TraceSettings& settings,
                        glm::vec3 o, glm::vec3 d, float t_near = 0.0f, int bounces = 0);

struct TracedPixel {
  glm::vec4 color{0.0f};   // shaded colour, alpha 1; or the background
  float view_depth = 0.0f;  // +inf where the ray hits nothing
};
TracedPixel tracePixel(const TracedScene& scene, const Environment& environment, const TraceSettings& settings,
                       const CameraRay& ray);

// What `--out` and `--depth-out` write: RGBA8 (the rasteriser's rounding of the clamped colour)
// and view depth in world units, +inf for the background, both with row 0 at the top.
struct TracedImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;
  std::vector<float> view_depth;
};
// Every pixel, rows shared out over the worker pool as they finish.
TracedImage traceImage(const TracedScene& scene, const Environment& environment, const TraceSettings& settings,
                       const Camera& camera, uint32_t width, uint32_t height);

}  // namespace boxcast
