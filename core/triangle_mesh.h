// A triangle mesh as the baker and the ground-truth renderer see it: shared positions, indexed
// triangles, and one normal per triangle corner (smooth inside a surface, split at creases, so a
// cube stays flat-shaded while a sphere stays smooth). Both the bake and `render --mode mesh`
// use these same normals, so shading differences measure the impostor, not the normals.
//
// Surface colour is optional and additive: per-corner colours (vertex colours, or an OBJ
// material's Kd copied to its faces' corners), or per-corner texture coordinates plus one albedo
// texture (an OBJ material's map_Kd). The runtime reads positions, triangles and corner_normals
// only; the baker reads the colour through albedoAt().
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "core/box.h"

namespace boxcast {

// An RGB albedo image as stored in its file (8-bit sRGB values scaled to [0,1], not linearised:
// the pack stores albedo in the same encoding). Row 0 is the image's top row.
struct AlbedoImage {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> rgb;  // rgb[y * width + x]

  // Bilinear, wrapping (OBJ texture coordinates repeat); v = 0 is the image's bottom row, as in OBJ.
  glm::vec3 sample(glm::vec2 uv) const;
};

inline constexpr float kDefaultAlbedo = 0.75f;  // grey where a mesh carries no colour

struct TriangleMesh;
// Edges used by one triangle only: 0 for a closed mesh, the length of its holes' rims otherwise.
size_t boundaryEdgeCount(const TriangleMesh& mesh);

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;     // indices into positions, counter-clockwise = outside
  std::vector<glm::vec3> corner_normals;  // 3 per triangle: corner k of triangle t at 3*t+k

  // Optional colour (empty = none). corner_colors: 3 per triangle like corner_normals, RGB in
  // [0,1]. corner_uvs: 3 per triangle, used only with albedo_texture.
  std::vector<glm::vec3> corner_colors;
  std::vector<glm::vec2> corner_uvs;
  std::shared_ptr<const AlbedoImage> albedo_texture;

  Box bounds() const {
    Box b{glm::vec3(1e30f), glm::vec3(-1e30f)};
    for (const glm::vec3& p : positions) {
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
    }
    return b;
  }

  bool hasColour() const { return !corner_colors.empty() || (albedo_texture && !corner_uvs.empty()); }

  // Albedo at barycentric (u, v) of `triangle` (p = (1-u-v) p0 + u p1 + v p2): the texture if the
  // mesh has one, else the interpolated corner colours, else kDefaultAlbedo grey.
  glm::vec3 albedoAt(uint32_t triangle, float u, float v) const;
};

// Fills corner_normals from the geometry: each corner averages (area-weighted) the normals of the
// faces around its vertex that lie within crease_degrees of its own face.
void computeCornerNormals(TriangleMesh& mesh, float crease_degrees = 50.0f);

}  // namespace boxcast
