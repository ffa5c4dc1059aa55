// A triangle mesh as the baker and the ground-truth renderer see it: shared positions, indexed
// triangles, and one normal per triangle corner (smooth inside a surface, split at creases, so a
// cube stays flat-shaded while a sphere stays smooth). Both the bake and `render --mode mesh`
// use these same normals, so shading differences measure the impostor, not the normals.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/box.h"

namespace boxcast {

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;     // indices into positions, counter-clockwise = outside
  std::vector<glm::vec3> corner_normals;  // 3 per triangle: corner k of triangle t at 3*t+k

  Box bounds() const {
    Box b{glm::vec3(1e30f), glm::vec3(-1e30f)};
    for (const glm::vec3& p : positions) {
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
    }
    return b;
  }
};

// Fills corner_normals from the geometry: each corner averages (area-weighted) the normals of the
// faces around its vertex that lie within crease_degrees of its own face.
void computeCornerNormals(TriangleMesh& mesh, float crease_degrees = 50.0f);

}  // namespace boxcast
