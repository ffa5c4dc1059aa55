// Bakes a mesh into planar multi-layer heightfields by casting rays with Embree.
#pragma once

#include <atomic>
#include <string>

#include "core/box.h"
#include "core/planar_layers.h"
#include "core/triangle_mesh.h"

namespace boxcast {

struct BakeMesh;  // baker/layer_grid_bake.h
class BakeRayCache;

struct PlanarBakeSettings {
  int resolution = 256;  // texels along u and v
  int layers = 4;        // depth layers (even)
  int axis = -1;         // -1 = choose automatically (the axis that loses the least surface)
  // Not part of the canonical text (they do not change the result):
  int threads = 0;                      // 0 = every core
  std::atomic<int>* rows_done = nullptr;  // progress: incremented once per finished texel row
  // Records this bake's rays, or replays them where the last bake that recorded cast the same.
  BakeRayCache* ray_cache = nullptr;

  // Canonical text of the settings, hashed into the pack so a changed setting re-bakes.
  std::string canonical() const;
};

struct PlanarBakeResult {
  PlanarLayers layers;
  Box box;                             // padded box the layers span
  double lost_surface_fraction = 0.0;  // crossings beyond the layer budget / all crossings
  int max_depth_complexity = 0;        // most crossings on one ray
};

// The impostor box for a mesh: its bounds padded on every side (a few texels at `resolution`) so
// that silhouettes fall inside the texture and no surface lies exactly on a box face.
Box paddedBox(const TriangleMesh& mesh, int resolution);
Box paddedBounds(const Box& bounds, int resolution);

// Bakes along settings.axis, or when it is -1 along the axis that loses the least surface.
PlanarBakeResult bakePlanar(const TriangleMesh& mesh, const PlanarBakeSettings& settings);

// Bakes in a given box (animation frames share one box that bounds them all).
PlanarBakeResult bakePlanarInBox(const TriangleMesh& mesh, const PlanarBakeSettings& settings, const Box& box);
// The same with the mesh's ray scene and shading built once (several bakes of one mesh).
PlanarBakeResult bakePlanarInBox(const BakeMesh& mesh, const PlanarBakeSettings& settings, const Box& box);

}  // namespace boxcast
