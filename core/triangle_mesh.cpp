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

glm::vec3 AlbedoImage::sample(glm::vec2 uv) const {
  if (width <= 0 || height <= 0) return glm::vec3(kDefaultAlbedo);
  const float x = (uv.x - std::floor(uv.x)) * static_cast<float>(width) - 0.5f;
  const float y = (1.0f - (uv.y - std::floor(uv.y))) * static_cast<float>(height) - 0.5f;
  const float x0 = std::floor(x), y0 = std::floor(y);
  const float fx = x - x0, fy = y - y0;
  auto at = [&](int i, int j) {
    i = ((i % width) + width) % width;
    j = ((j % height) + height) % height;
    return rgb[static_cast<size_t>(j) * width + i];
  };
  const int i = static_cast<int>(x0), j = static_cast<int>(y0);
  return glm::mix(glm::mix(at(i, j), at(i + 1, j), fx), glm::mix(at(i, j + 1), at(i + 1, j + 1), fx), fy);
}

glm::vec3 TriangleMesh::albedoAt(uint32_t triangle, float u, float v) const {
  const size_t c = 3 * static_cast<size_t>(triangle);
  const float w = 1.0f - u - v;
  if (albedo_texture && c + 2 < corner_uvs.size())
    return albedo_texture->sample(w * corner_uvs[c] + u * corner_uvs[c + 1] + v * corner_uvs[c + 2]);
  if (c + 2 < corner_colors.size())
    return glm::clamp(w * corner_colors[c] + u * corner_colors[c + 1] + v * corner_colors[c + 2], 0.0f, 1.0f);
  return glm::vec3(kDefaultAlbedo);
}

}  // namespace boxcast
