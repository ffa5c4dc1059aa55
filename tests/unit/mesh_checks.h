// Geometry checks the mesh tests share.
#pragma once

#include <glm/glm.hpp>

#include "core/triangle_mesh.h"

namespace boxcast::test {

// Divergence theorem: the enclosed volume, positive for a closed mesh wound counter-clockwise
// from outside.
inline double signedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return volume;
}

}  // namespace boxcast::test
