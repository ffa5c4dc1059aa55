// Open test shapes shared by the unit tests (the bake and the CPU search) and the GPU tests (the
// rendered impostor against the mesh): a box with two windows that line up, so that the mesh shows
// the background through them.
#pragma once

#include <cmath>
#include <map>
#include <tuple>

#include <glm/glm.hpp>

#include "core/triangle_mesh.h"

namespace boxcast::test {

// The cube [-1, 1]^3 with a square window of half-width `window` in the middle of its -x and +x
// faces, turned `turn_degrees` about +y. Turned 45 degrees, a bake along z crosses both windows
// at a slant: the winding number closes each with a cap that is a layer boundary (an entry over
// one window, an exit over the other), and the windows line up along windowAxis().
inline TriangleMesh windowedBox(float window = 0.5f, float turn_degrees = 45.0f) {
  TriangleMesh mesh;
  std::map<std::tuple<float, float, float>, uint32_t> index;
  const auto vertex = [&](glm::vec3 p) {
    const auto [it, added] = index.try_emplace({p.x, p.y, p.z}, static_cast<uint32_t>(mesh.positions.size()));
    if (added) mesh.positions.push_back(p);
    return it->second;
  };
  // Each face as a 3 x 3 grid of quads split at -window and +window, outward; the middle quad of
  // the +-x faces is the window.
  const float cuts[4] = {-1.0f, -window, window, 1.0f};
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          if (axis == 0 && a == 1 && b == 1) continue;
          glm::vec3 p[4];
          const int corners[4][2] = {{a, b}, {a + 1, b}, {a + 1, b + 1}, {a, b + 1}};
          for (int k = 0; k < 4; ++k) {
            p[k][axis] = side;
            p[k][u] = cuts[corners[k][0]];
            p[k][v] = cuts[corners[k][1]];
          }
          // (u, v, axis) is right-handed, so the corners run counter-clockwise seen from +axis.
          uint32_t q[4];
          for (int k = 0; k < 4; ++k) q[k] = vertex(p[k]);
          if (side > 0.0f) {
            mesh.triangles.push_back({q[0], q[1], q[2]});
            mesh.triangles.push_back({q[0], q[2], q[3]});
          } else {
            mesh.triangles.push_back({q[0], q[2], q[1]});
            mesh.triangles.push_back({q[0], q[3], q[2]});
          }
        }
    }
  const float c = std::cos(glm::radians(turn_degrees)), s = std::sin(glm::radians(turn_degrees));
  for (glm::vec3& p : mesh.positions) p = glm::vec3(c * p.x + s * p.z, p.y, -s * p.x + c * p.z);
  computeCornerNormals(mesh);
  return mesh;
}

// The direction the windows of windowedBox(w, turn_degrees) line up along: its turned x axis.
inline glm::vec3 windowAxis(float turn_degrees = 45.0f) {
  return glm::vec3(std::cos(glm::radians(turn_degrees)), 0.0f, -std::sin(glm::radians(turn_degrees)));
}

}  // namespace boxcast::test
