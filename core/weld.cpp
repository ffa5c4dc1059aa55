#include "core/weld.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace boxcast {
namespace {

// Keeps the entries of the triangles `keep` marks from an array of 3 per triangle (empty stays empty).
template <typename T>
void keepCorners(std::vector<T>& corners, const std::vector<uint8_t>& keep) {
  if (corners.empty()) return;
  size_t out = 0;
  for (size_t t = 0; t < keep.size(); ++t)
    if (keep[t])
      for (size_t k = 0; k < 3; ++k) corners[out++] = corners[3 * t + k];
  corners.resize(out);
}

// The same for an array of one per triangle.
template <typename T>
void keepTriangles(std::vector<T>& per_triangle, const std::vector<uint8_t>& keep) {
  if (per_triangle.empty()) return;
  size_t out = 0;
  for (size_t t = 0; t < keep.size(); ++t)
    if (keep[t]) per_triangle[out++] = per_triangle[t];
  per_triangle.resize(out);
}

}  // namespace

// Every field of TriangleMesh is either renumbered, kept in step with dropped triangles, or shared
// unchanged (the materials) below. A field added to TriangleMesh changes its size: say here what
// welding does to it (per corner: keepCorners; per triangle: keepTriangles).
static_assert(sizeof(TriangleMesh) == 7 * sizeof(std::vector<int>),
              "TriangleMesh has a new field: weldCoincidentPositions must keep it in step");

WeldResult weldCoincidentPositions(TriangleMesh& mesh) {
  WeldResult result;
  const size_t n = mesh.positions.size();
  if (n == 0) return result;
  const Box box = mesh.bounds();
  const float tolerance = kWeldTolerance * glm::length(box.max - box.min);
  // Cells two tolerances wide: a position within the tolerance of another lies in its cell or in
  // the neighbour across the nearer face on each axis, so 8 cells are searched, not 27. Cell
  // coordinates stay below 2^20 (the box is 1 / kWeldTolerance tolerances across), 21 bits each.
  const float cell = tolerance > 0.0f ? 2.0f * tolerance : 1.0f;
  const auto cellOf = [&](glm::vec3 p) { return glm::floor((p - box.min) / cell); };
  const auto key = [](glm::vec3 c) {
    return uint64_t(uint32_t(c.x)) | uint64_t(uint32_t(c.y)) << 21 | uint64_t(uint32_t(c.z)) << 42;
  };
  std::unordered_map<uint64_t, uint32_t> first_in_cell;  // the cell's first kept position
  first_in_cell.reserve(n);
  std::vector<uint32_t> next_in_cell;                    // the cell's kept positions, chained
  std::vector<uint32_t> kept_index(n);                   // position -> index in the welded positions
  std::vector<glm::vec3> kept;
  kept.reserve(n);
  constexpr uint32_t kNone = ~0u;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 p = mesh.positions[i];
    const glm::vec3 c = cellOf(p);
    const glm::vec3 within = (p - box.min) / cell - c;  // [0, 1) inside the cell
    const glm::vec3 side(within.x < 0.5f ? -1.0f : 1.0f, within.y < 0.5f ? -1.0f : 1.0f, within.z < 0.5f ? -1.0f : 1.0f);
    uint32_t found = kNone;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::vec3 q = c + glm::vec3(corner & 1 ? side.x : 0.0f, corner & 2 ? side.y : 0.0f, corner & 4 ? side.z : 0.0f);
      if (q.x < 0.0f || q.y < 0.0f || q.z < 0.0f) continue;
      const auto it = first_in_cell.find(key(q));
      for (uint32_t k = it == first_in_cell.end() ? kNone : it->second; k != kNone; k = next_in_cell[k]) {
        const glm::vec3 d = glm::abs(kept[k] - p);
        if (std::max(d.x, std::max(d.y, d.z)) <= tolerance && (found == kNone || k < found)) found = k;
      }
    }
    if (found == kNone) {
      found = static_cast<uint32_t>(kept.size());
      kept.push_back(p);
      const auto [it, inserted] = first_in_cell.try_emplace(key(c), found);
      next_in_cell.push_back(inserted ? kNone : it->second);
      if (!inserted) it->second = found;
    }
    kept_index[i] = found;
  }
  result.positions_merged = n - kept.size();
  if (result.positions_merged == 0) return result;

  std::vector<uint8_t> keep(mesh.triangles.size(), 1);
  size_t out = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    const glm::uvec3 welded(kept_index[tri.x], kept_index[tri.y], kept_index[tri.z]);
    keep[t] = welded.x != welded.y && welded.y != welded.z && welded.z != welded.x;
    if (keep[t]) mesh.triangles[out++] = welded;
  }
  result.triangles_dropped = mesh.triangles.size() - out;
  mesh.triangles.resize(out);
  if (result.triangles_dropped > 0) {
    keepCorners(mesh.corner_normals, keep);
    keepCorners(mesh.corner_colors, keep);
    keepCorners(mesh.corner_uvs, keep);
    keepTriangles(mesh.triangle_materials, keep);
  }
  // Positions no triangle uses any more are kept: only the welded ones go, so the welded mesh's
  // positions are the original's first copies, in their order.
  mesh.positions = std::move(kept);
  return result;
}

}  // namespace boxcast
