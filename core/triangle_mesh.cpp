// Corner normals with a crease angle: smooth across gentle curvature (a tessellated sphere), split
// across sharp edges (a cube), so the bake and the ground-truth raster shade the same surface.
#include "core/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace boxcast {

size_t boundaryEdgeCount(const TriangleMesh& mesh) {
  // Every edge as one sorted 64-bit key (lower index high); an edge whose key appears once is open.
  std::vector<uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
      edges.push_back(a << 32 | b);
    }
  std::sort(edges.begin(), edges.end());
  size_t open = 0;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    open += j - i == 1;
    i = j;
  }
  return open;
}

void computeCornerNormals(TriangleMesh& mesh, float crease_degrees) {
  const size_t triangle_count = mesh.triangles.size();

  // Unnormalised face normals: their length is twice the area, which gives the area weighting.
  std::vector<glm::vec3> face_area_normal(triangle_count);
  std::vector<glm::vec3> face_unit_normal(triangle_count, glm::vec3(0.0f));
  for (size_t t = 0; t < triangle_count; ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    const glm::vec3 n = glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                                   mesh.positions[tri.z] - mesh.positions[tri.x]);
    face_area_normal[t] = n;
    const float len = glm::length(n);
    if (len > 0.0f) face_unit_normal[t] = n / len;
  }

  // Faces around each vertex, as a compressed adjacency list (offsets + flat face list).
  std::vector<uint32_t> offsets(mesh.positions.size() + 1, 0);
  for (const glm::uvec3& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++offsets[tri[k] + 1];
  for (size_t v = 1; v < offsets.size(); ++v) offsets[v] += offsets[v - 1];
  std::vector<uint32_t> vertex_faces(offsets.back());
  std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (size_t t = 0; t < triangle_count; ++t)
    for (int k = 0; k < 3; ++k) vertex_faces[fill[mesh.triangles[t][k]]++] = static_cast<uint32_t>(t);

  const float cos_crease = std::cos(glm::radians(crease_degrees));
  mesh.corner_normals.assign(3 * triangle_count, glm::vec3(0.0f));
  for (size_t t = 0; t < triangle_count; ++t) {
    const glm::vec3 own = face_unit_normal[t];
    const bool degenerate = own == glm::vec3(0.0f);
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[t][k];
      glm::vec3 sum(0.0f);
      for (uint32_t f = offsets[v]; f < offsets[v + 1]; ++f) {
        const uint32_t other = vertex_faces[f];
        // A zero-area face has no direction of its own: it borrows all its neighbours'.
        if (degenerate || glm::dot(face_unit_normal[other], own) >= cos_crease)
          sum += face_area_normal[other];
      }
      const float len = glm::length(sum);
      mesh.corner_normals[3 * t + k] = len > 0.0f ? sum / len : own;
    }
  }
}

}  // namespace boxcast

namespace boxcast {

void paintWhite(TriangleMesh& mesh) {
  mesh.materials.clear();
  mesh.triangle_materials.clear();
  mesh.corner_uvs.clear();
  mesh.corner_colors.assign(3 * mesh.triangles.size(), glm::vec3(1.0f));
}

glm::vec3 TriangleMesh::cornerFactor(size_t corner) const {
  glm::vec3 factor = corner < corner_colors.size() ? srgbToLinear(glm::clamp(corner_colors[corner], 0.0f, 1.0f))
                                                   : glm::vec3(1.0f);
  if (const SurfaceMaterial* material = materialOf(corner / 3)) factor *= material->base_color;
  return factor;
}

glm::vec3 TriangleMesh::albedoAt(uint32_t triangle, float u, float v) const {
  if (!hasColour()) return glm::vec3(kDefaultAlbedo);
  const size_t c = 3 * static_cast<size_t>(triangle);
  const float w = 1.0f - u - v;
  glm::vec3 linear = w * cornerFactor(c) + u * cornerFactor(c + 1) + v * cornerFactor(c + 2);
  const SurfaceMaterial* material = materialOf(triangle);
  // A face of one colour and no texture is that colour exactly (no round trip through linear).
  const bool textured = material && material->texture && c + 2 < corner_uvs.size();
  if (!textured && (!material || material->base_color == glm::vec3(1.0f)) && c + 2 < corner_colors.size() &&
      corner_colors[c] == corner_colors[c + 1] && corner_colors[c] == corner_colors[c + 2])
    return glm::clamp(corner_colors[c], 0.0f, 1.0f);
  if (textured)
    linear *= material->texture->sampleLinear(w * corner_uvs[c] + u * corner_uvs[c + 1] + v * corner_uvs[c + 2],
                                              material->wrap_u, material->wrap_v);
  return linearToSrgb(glm::clamp(linear, 0.0f, 1.0f));
}

}  // namespace boxcast
