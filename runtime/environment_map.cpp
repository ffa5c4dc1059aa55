#include "runtime/environment_map.h"

namespace boxcast {

glm::vec3 cubeTexelDirection(int face, float s, float t) {
  const float sc = 2.0f * s - 1.0f, tc = 2.0f * t - 1.0f;
  switch (face) {
    case 0: return {1.0f, -tc, -sc};   // +x: sc = -z, tc = -y
    case 1: return {-1.0f, -tc, sc};   // -x: sc = +z, tc = -y
    case 2: return {sc, 1.0f, tc};     // +y: sc = +x, tc = +z
    case 3: return {sc, -1.0f, -tc};   // -y: sc = +x, tc = -z
    case 4: return {sc, -tc, 1.0f};    // +z: sc = +x, tc = -y
    default: return {-sc, -tc, -1.0f}; // -z: sc = -x, tc = -y
  }
}

EnvironmentCube environmentCube(const std::function<glm::vec3(glm::vec3)>& radiance, uint32_t size) {
  EnvironmentCube cube;
  cube.size = size;
  cube.texels.resize(size_t(6) * size * size);
  for (int f = 0; f < 6; ++f)
    for (uint32_t y = 0; y < size; ++y)
      for (uint32_t x = 0; x < size; ++x) {
        const glm::vec3 d = cubeTexelDirection(f, (float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size));
        cube.texels[(size_t(f) * size + y) * size + x] = glm::vec4(radiance(glm::normalize(d)), 1.0f);
      }
  return cube;
}

}  // namespace boxcast
