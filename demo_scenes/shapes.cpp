// Procedural shapes with analytic surfaces. All are closed and wound counter-clockwise seen from
// outside (the baker's inside test and back-face culling both rely on it).
#include "demo_scenes/shapes.h"

#include <algorithm>
#include <cmath>

namespace boxcast {
namespace {

constexpr float kPi = 3.14159265358979f;

// Splits quad (a, b, c, d), counter-clockwise from outside, into two triangles.
void addQuad(TriangleMesh& mesh, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  mesh.triangles.emplace_back(a, b, c);
  mesh.triangles.emplace_back(a, c, d);
}

}  // namespace

TriangleMesh makeSphere(float radius, int segments) {
  segments = std::max(segments, 4);
  const int rows = std::max(segments / 2, 2);  // latitude bands, pole to pole
  TriangleMesh mesh;
  mesh.positions.emplace_back(0.0f, 0.0f, radius);  // north pole, index 0
  for (int row = 1; row < rows; ++row) {
    const float theta = kPi * static_cast<float>(row) / static_cast<float>(rows);
    for (int s = 0; s < segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      mesh.positions.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                                  radius * std::cos(theta));
    }
  }
  const auto south = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(0.0f, 0.0f, -radius);

  // Ring vertices wrap around (no seam duplicates), so the surface is closed and smooth.
  auto ring = [&](int row, int s) { return static_cast<uint32_t>(1 + (row - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.emplace_back(0u, ring(1, s), ring(1, s + 1));
    for (int row = 1; row + 1 < rows; ++row) addQuad(mesh, ring(row, s), ring(row + 1, s), ring(row + 1, s + 1), ring(row, s + 1));
    mesh.triangles.emplace_back(ring(rows - 1, s), south, ring(rows - 1, s + 1));
  }
  computeCornerNormals(mesh);
  return mesh;
}

TriangleMesh makeCube(float size) {
  TriangleMesh mesh;
  const float h = 0.5f * size;
  // Vertex index bits: 1 = +x, 2 = +y, 4 = +z.
  for (uint32_t v = 0; v < 8; ++v) mesh.positions.emplace_back(v & 1 ? h : -h, v & 2 ? h : -h, v & 4 ? h : -h);
  addQuad(mesh, 0, 4, 6, 2);  // -x
  addQuad(mesh, 1, 3, 7, 5);  // +x
  addQuad(mesh, 0, 1, 5, 4);  // -y
  addQuad(mesh, 2, 6, 7, 3);  // +y
  addQuad(mesh, 0, 2, 3, 1);  // -z
  addQuad(mesh, 4, 5, 7, 6);  // +z
  computeCornerNormals(mesh);  // 90 degree edges exceed the crease angle: flat faces
  return mesh;
}

TriangleMesh makeTorus(float major, float minor, int major_segments, int minor_segments) {
  major_segments = std::max(major_segments, 3);
  minor_segments = std::max(minor_segments, 3);
  TriangleMesh mesh;
  for (int i = 0; i < major_segments; ++i) {
    const float theta = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(major_segments);
    for (int j = 0; j < minor_segments; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(minor_segments);
      const float ring = major + minor * std::cos(phi);
      mesh.positions.emplace_back(ring * std::cos(theta), ring * std::sin(theta), minor * std::sin(phi));
    }
  }
  auto vertex = [&](int i, int j) {
    return static_cast<uint32_t>((i % major_segments) * minor_segments + (j % minor_segments));
  };
  // d/dtheta x d/dphi points out of the tube, so (i,j) -> (i+1,j) -> (i+1,j+1) is outward CCW.
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) addQuad(mesh, vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1));
  computeCornerNormals(mesh);
  return mesh;
}

}  // namespace boxcast
