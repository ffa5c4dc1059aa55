#include "runtime/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace boxcast {

glm::vec3 Camera::up() const {
  const glm::vec3 dir = glm::normalize(target - eye);
  return std::abs(dir.y) > 0.999f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
}

glm::mat4 Camera::view() const { return glm::lookAtRH(eye, target, up()); }

glm::mat4 Camera::projection(float aspect) const {
  const float f = 1.0f / std::tan(glm::radians(fov_y_degrees) * 0.5f);
  glm::mat4 p(0.0f);  // glm is column-major: p[column][row]
  p[0][0] = f / aspect;
  p[1][1] = -f;  // Vulkan clip space has y down
  p[2][3] = -1.0f;  // w = view depth
  p[3][2] = near_plane;  // z = near, so depth = near / view depth
  return p;
}

float pixelAngle(const Camera& camera, uint32_t height) {
  return 2.0f * std::tan(glm::radians(camera.fov_y_degrees) * 0.5f) / static_cast<float>(std::max(height, 1u));
}

shader::FrameUniforms makeFrameUniforms(const Camera& camera, const Light& light, uint32_t width,
                                        uint32_t height, double time_s) {
  shader::FrameUniforms u{};
  u.view = camera.view();
  u.proj = camera.projection(static_cast<float>(width) / static_cast<float>(height));
  u.view_proj = u.proj * u.view;
  u.eye_world = glm::vec4(camera.eye, 1.0f);
  u.light_dir = glm::vec4(glm::normalize(light.direction_to_light), 0.0f);
  u.light_color = glm::vec4(light.color, light.ambient);
  u.viewport = glm::vec4(static_cast<float>(width), static_cast<float>(height), camera.near_plane,
                         pixelAngle(camera, height));
  // Whole seconds wrap every 2^24 s (194 days) so they stay exact in a float; animation.h reduces
  // them modulo the frame count in integers, so the wrap only matters if 2^24 is not a multiple
  // of the loop length.
  const double whole = std::floor(std::max(time_s, 0.0));
  u.time = glm::vec4(float(std::fmod(whole, 16777216.0)), float(std::max(time_s, 0.0) - whole), 0.0f, 0.0f);
  return u;
}

}  // namespace boxcast
