#include "scene/camera.h"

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

float minimumOrbitDistance(const glm::vec3& target) {
  // A hundred float ulps of the target's largest coordinate: eye - target stays non-zero.
  const glm::vec3 a = glm::abs(target);
  return std::max(1e-6f, 1e-5f * std::max({a.x, a.y, a.z}));
}

void orbitCamera(Camera& camera, float yaw_delta, float pitch_delta, double zoom_steps) {
  const float min_distance = minimumOrbitDistance(camera.target);
  glm::vec3 offset = camera.eye - camera.target;
  float distance = glm::length(offset);
  if (!(distance >= min_distance)) {  // on the target (or NaN): step back along +z
    offset = glm::vec3(0.0f, 0.0f, min_distance);
    distance = min_distance;
  }
  const float yaw = std::atan2(offset.x, offset.z) + yaw_delta;
  const float pitch = std::clamp(std::asin(std::clamp(offset.y / distance, -1.0f, 1.0f)) + pitch_delta, -1.5f, 1.5f);
  distance = std::max(min_distance, float(double(distance) * std::pow(0.9, zoom_steps)));
  camera.eye = camera.target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                                    std::cos(pitch) * std::cos(yaw));
}

float pixelAngle(const Camera& camera, uint32_t height) {
  return 2.0f * std::tan(glm::radians(camera.fov_y_degrees) * 0.5f) / static_cast<float>(std::max(height, 1u));
}

shader::FrameUniforms makeFrameUniforms(const Camera& camera, const Light& light, uint32_t width,
                                        uint32_t height) {
  shader::FrameUniforms u{};
  u.view = camera.view();
  u.proj = camera.projection(static_cast<float>(width) / static_cast<float>(height));
  u.view_proj = u.proj * u.view;
  u.eye_world = glm::vec4(camera.eye, 1.0f);
  u.light_dir = glm::vec4(glm::normalize(light.direction_to_light), 0.0f);
  u.light_color = glm::vec4(light.color, light.ambient);
  u.viewport = glm::vec4(static_cast<float>(width), static_cast<float>(height), camera.near_plane,
                         pixelAngle(camera, height));
  return u;
}

}  // namespace boxcast
