// A look-at camera with Vulkan's clip conventions: y down in clip space (so images come out
// upright), reversed-Z with an infinite far plane (depth = near / view depth: precise far away,
// 0 = background).
#pragma once

#include <glm/glm.hpp>

#include "gpu_types.h"

namespace boxcast {

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 3.0f};
  glm::vec3 target{0.0f};
  float fov_y_degrees = 45.0f;
  float near_plane = 0.01f;  // world units

  // +y, unless the view is (nearly) along y, then +z: exact axis views stay well defined.
  glm::vec3 up() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
};

struct Light {
  glm::vec3 direction_to_light = glm::normalize(glm::vec3(0.4f, 0.8f, 0.6f));
  glm::vec3 color{0.9f};
  float ambient = 0.15f;
  // Soft shadows: the light is a disc this wide about its direction (radians, the scene gives
  // degrees), sampled at shadow_samples directions (shaders/shared/light_disc.h). One sample
  // and no radius: a point at infinity, hard shadows.
  float angular_radius = 0.0f;
  int shadow_samples = 1;
};

shader::FrameUniforms makeFrameUniforms(const Camera& camera, const Light& light, uint32_t width,
                                        uint32_t height);

// The window's orbit about the target: yaw and pitch turned by the deltas (radians; pitch kept
// within +-1.5), the distance scaled by 0.9^zoom_steps. The eye never reaches the target, where
// the view direction (and every angle derived from it) would be NaN: an eye on the target moves
// back along +z, and zooming in stops at a distance the floats around the target still resolve.
void orbitCamera(Camera& camera, float yaw_delta, float pitch_delta, double zoom_steps);
// The smallest eye-target distance orbitCamera keeps (relative to the target's magnitude).
float minimumOrbitDistance(const glm::vec3& target);

// World units one pixel spans at unit distance from the eye, 2 tan(fov_y / 2) / height: the texel
// search's screen bound (FrameUniforms::viewport.w).
float pixelAngle(const Camera& camera, uint32_t height);

// View depth from a reversed-Z infinite depth-buffer value (+inf for the background, 0).
inline float viewDepthFromDepthBuffer(float z, float near_plane) {
  return z > 0.0f ? near_plane / z : INFINITY;
}

}  // namespace boxcast
