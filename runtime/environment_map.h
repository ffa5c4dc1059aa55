// A scene's environment (an equirectangular image or six faces, raytrace/environment.h) as the
// impostor effects read it on the GPU: resampled into a cube map of RGBA32F texels in Vulkan's
// layout, which the shaders sample by direction (impostor_common.glsl, environmentRadiance). The
// runtime takes the radiance as a function, so it needs nothing of the ray tracer's classes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast {

// Texels per face side: a 2048x1024 equirectangular image has 2048 / 4 = 512 texels per quarter
// turn at the horizon; half of that loses little to bilinear filtering and costs 6 MiB.
inline constexpr uint32_t kEnvironmentCubeSize = 256;

struct EnvironmentCube {
  uint32_t size = 0;               // texels per face side
  std::vector<glm::vec4> texels;   // face-major (+x, -x, +y, -y, +z, -z), rows top to bottom
};

// The world direction through texel centre (s, t) in [0, 1]^2 of cube face `face`, as Vulkan's cube
// map sampling selects the face and its coordinates (the spec's table: on +x, s runs along -z and
// t along -y, and so on). Not normalised.
glm::vec3 cubeTexelDirection(int face, float s, float t);

// `radiance` sampled at every texel centre of a cube of `size` texels a side.
EnvironmentCube environmentCube(const std::function<glm::vec3(glm::vec3)>& radiance, uint32_t size = kEnvironmentCubeSize);

}  // namespace boxcast
