// Bakes a mesh into cube-map spherical depth layers (core/cube_layers.h) with Embree.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include "core/box.h"
#include "core/cube_layers.h"
#include "core/triangle_mesh.h"

namespace boxcast {

struct BakeMesh;  // baker/layer_grid_bake.h
class BakeRayCache;

struct CubeBakeSettings {
  int resolution = 128;  // texels along each side of each face
  int layers = 4;        // depth layers (even, 2..8)
  std::optional<glm::vec3> centre;  // unset: chosen by chooseCubeCentre
  // Not part of the canonical text:
  int threads = 0;
  std::atomic<int>* rows_done = nullptr;  // incremented once per finished face row (6 R in all)
  BakeRayCache* ray_cache = nullptr;      // as PlanarBakeSettings::ray_cache

  std::string canonical() const;
};

struct CubeBakeResult {
  CubeLayers cube;
  double lost_surface_fraction = 0.0;
  int max_depth_complexity = 0;
};

// The centre that loses the fewest layers: a quick low-resolution bake from the box centre, the
// vertex centroid and a 3x3x3 grid of points in the middle half of the box; on a tie (within 0.1%
// of the surface) the candidate nearest the box centre.
glm::vec3 chooseCubeCentre(const TriangleMesh& mesh, const Box& box, int layers, int threads = 0);
glm::vec3 chooseCubeCentre(const BakeMesh& mesh, const Box& box, int layers, int threads = 0);

// Bakes from settings.centre (or the chosen centre); radius = distance to the farthest box corner,
// so every point of the box has a normalised radial distance <= 1.
CubeBakeResult bakeCube(const TriangleMesh& mesh, const CubeBakeSettings& settings, const Box& box);
// The same with the mesh's ray scene and shading built once (several bakes of one mesh).
CubeBakeResult bakeCube(const BakeMesh& mesh, const CubeBakeSettings& settings, const Box& box);

}  // namespace boxcast
