// A triangle mesh as the baker and the ground-truth renderer see it: shared positions, indexed
// triangles, and one normal per triangle corner (smooth inside a surface, split at creases, so a
// cube stays flat-shaded while a sphere stays smooth). Both the bake and `render --mode mesh`
// use these same normals, so shading differences measure the impostor, not the normals.
//
// Surface colour is optional: per-corner colours (vertex colours, or an OBJ material's Kd copied to
// its faces' corners) and materials (core/surface_material.h: a base colour times an albedo
// texture, read at per-corner texture coordinates), multiplied in linear light. The baker and the
// ray tracer read it through albedoAt(); the GPU's mesh pass uploads cornerFactor() and the
// textures, and computes the same product per pixel (shaders/mesh.frag).
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "core/box.h"
#include "core/surface_material.h"

namespace boxcast {

inline constexpr float kDefaultAlbedo = 0.75f;  // grey where a mesh carries no colour

struct TriangleMesh;
// Edges used by one triangle only: 0 for a closed mesh, the length of its holes' rims otherwise.
size_t boundaryEdgeCount(const TriangleMesh& mesh);

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;     // indices into positions, counter-clockwise = outside
  std::vector<glm::vec3> corner_normals;  // 3 per triangle: corner k of triangle t at 3*t+k

  // Optional colour (empty = none). corner_colors: 3 per triangle like corner_normals, RGB in
  // [0,1] as files store them (sRGB). corner_uvs: 3 per triangle, read by textured materials.
  // triangle_materials: per triangle, an index into materials (empty: every triangle has material 0).
  std::vector<glm::vec3> corner_colors;
  std::vector<glm::vec2> corner_uvs;
  std::vector<SurfaceMaterial> materials;
  std::vector<uint32_t> triangle_materials;

  Box bounds() const {
    Box b{glm::vec3(1e30f), glm::vec3(-1e30f)};
    for (const glm::vec3& p : positions) {
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
    }
    return b;
  }

  bool hasColour() const { return !corner_colors.empty() || !materials.empty(); }

  // The material of `triangle` (nullptr when the mesh has none).
  const SurfaceMaterial* materialOf(size_t triangle) const {
    if (materials.empty()) return nullptr;
    const size_t m = triangle < triangle_materials.size() ? triangle_materials[triangle] : 0;
    return &materials[m < materials.size() ? m : 0];
  }
  // Linear factor of corner c (= 3 * triangle + k): its colour decoded, times its material's base
  // colour; white where it has neither.
  glm::vec3 cornerFactor(size_t corner) const;

  // Albedo (sRGB-encoded, as the pack stores it) at barycentric (u, v) of `triangle`
  // (p = (1-u-v) p0 + u p1 + v p2): the corner factors interpolated, times the material's texture
  // at the interpolated uv, encoded; kDefaultAlbedo grey for a mesh without colour.
  glm::vec3 albedoAt(uint32_t triangle, float u, float v) const;
};

// The tint that draws `mesh` as albedoAt colours it on a renderer that multiplies a mesh's own
// colour (white where it has none: runtime/gpu_mesh.h) by the draw's tint: kDefaultAlbedo grey for
// a mesh without colour, white for one with.
inline glm::vec3 groundTruthTint(const TriangleMesh& mesh) {
  return glm::vec3(mesh.hasColour() ? 1.0f : kDefaultAlbedo);
}

// Replaces the mesh's colours by white corners: a scene's polygon mesh is drawn in its scene albedo
// alone, whatever colours its file holds, by the rasteriser and the ray tracer alike.
void paintWhite(TriangleMesh& mesh);

// Fills corner_normals from the geometry: each corner averages (area-weighted) the normals of the
// faces around its vertex that lie within crease_degrees of its own face.
void computeCornerNormals(TriangleMesh& mesh, float crease_degrees = 50.0f);

}  // namespace boxcast
