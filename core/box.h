// An axis-aligned box in model units: the volume an impostor is drawn in and its textures span.
#pragma once

#include <glm/glm.hpp>

namespace boxcast {

struct Box {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};

  glm::vec3 size() const { return max - min; }
  glm::vec3 centre() const { return 0.5f * (min + max); }
  float diagonal() const { return glm::length(max - min); }
  // Maps a model-space point to box coordinates, [0,1]^3 inside the box.
  glm::vec3 toUnit(const glm::vec3& p) const { return (p - min) / size(); }
};

}  // namespace boxcast
