// Planar multi-layer heightfield bake (Policarpo & Oliveira, "Relief Mapping of Non-Height-Field
// Surface Details"; Risser, "True Impostors"). One Embree ray per texel along +axis collects every
// surface crossing in a single traversal (ray_scene.h); its intervals fill the texel's layer pairs.
#include "baker/planar_bake.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "baker/layer_grid_bake.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

constexpr int kAutoAxisResolution = 64;
constexpr double kAutoAxisTie = 1e-3;

struct BakeInput {
  const RayScene& rays;
  const SurfaceShading& shading;
  Box box;
};

// `albedo` false bakes no colour (the axis search only counts what is lost).
// `cache`: records the rays, or replays them (BakeRayCache).
GridBake bakeAxis(const BakeInput& in, int axis, int resolution, int layer_count, int threads,
                  std::atomic<int>* rows_done, bool albedo, BakeRayCache* cache = nullptr) {
  GridBake bake(resolution, layer_count, axis, albedo, in.shading.winding != nullptr);
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const glm::vec3 size = in.box.size();
  const bool replay = cache && cache->begin({double(reinterpret_cast<uintptr_t>(&in.shading)), double(axis),
                                             double(resolution), in.box.min.x, in.box.min.y, in.box.min.z,
                                             in.box.max.x, in.box.max.y, in.box.max.z},
                                            resolution, resolution);
  const float margin = 1e-3f * size[axis];  // start just outside the box
  glm::vec3 direction(0.0f);
  direction[axis] = 1.0f;
  // Re-cast offsets for rays whose crossings come out unbalanced (castIntervals): a thousandth
  // of a texel, in two independent directions, so no edge or vertex can be on all three rays.
  glm::vec3 nudge[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
  nudge[0][a1] = 1e-3f * size[a1] / static_cast<float>(resolution);
  nudge[0][a2] = 0.618e-3f * size[a2] / static_cast<float>(resolution);
  nudge[1][a1] = -0.618e-3f * size[a1] / static_cast<float>(resolution);
  nudge[1][a2] = 1e-3f * size[a2] / static_cast<float>(resolution);
  forEachTexel(
      resolution, threads,
      [&](int i, int j, CrossingCollector& collector) {
        glm::vec3 origin;
        origin[a1] = in.box.min[a1] + (static_cast<float>(i) + 0.5f) / static_cast<float>(resolution) * size[a1];
        origin[a2] = in.box.min[a2] + (static_cast<float>(j) + 0.5f) / static_cast<float>(resolution) * size[a2];
        origin[axis] = in.box.min[axis] - margin;
        thread_local RayIntervals found;
        if (replay) {
          cache->replay(j, i, found);
        } else {
          castIntervals(in.rays, collector, in.shading.face_normal,
                        {origin, direction, size[axis] + 2.0f * margin, nudge, 2, false, in.shading.winding.get(),
                         kSurfaceShellCells * size[axis] / static_cast<float>(resolution)},
                        found);
          if (cache) cache->record(j, found);
        }
        return storeIntervals(in.shading, found, margin, 1.0f / size[axis], glm::vec3(0.0f), bake, i, j);
      },
      bake.stats, rows_done);
  matchLayerSlots(bake);
  dilateEmptyPairs(bake);
  flagSides(bake, in.rays, [&](int i, int j, float depth) {
    glm::vec3 p;
    p[a1] = in.box.min[a1] + (static_cast<float>(i) + 0.5f) / static_cast<float>(resolution) * size[a1];
    p[a2] = in.box.min[a2] + (static_cast<float>(j) + 0.5f) / static_cast<float>(resolution) * size[a2];
    p[axis] = in.box.min[axis] + depth * size[axis];
    return p;
  }, threads);
  dropUnusedCaps({&bake.layers, 1});
  return bake;
}

// The axis that loses the least surface at a quick low resolution; on a tie, the axis along the
// smallest extent (the largest projected area, so the most texels cover the object).
int chooseAxis(const BakeInput& in, int layer_count, int threads) {
  double loss[3];
  for (int axis = 0; axis < 3; ++axis)
    loss[axis] = bakeAxis(in, axis, kAutoAxisResolution, layer_count, threads, nullptr, false).stats.lostFraction();
  const double best = std::min({loss[0], loss[1], loss[2]});
  const glm::vec3 size = in.box.size();
  int chosen = -1;
  for (int axis = 0; axis < 3; ++axis)
    if (loss[axis] <= best + kAutoAxisTie && (chosen < 0 || size[axis] < size[chosen])) chosen = axis;
  return chosen;
}

void checkSettings(const PlanarBakeSettings& settings) {
  if (settings.resolution < 1 || settings.resolution > 8192)
    throw InputError("--resolution", std::to_string(settings.resolution) + " is outside 1..8192");
  if (settings.layers < 2 || settings.layers > 8 || settings.layers % 2 != 0)
    throw InputError("--layers", std::to_string(settings.layers) + " must be even, 2..8");
  if (settings.axis < -1 || settings.axis > 2) throw InputError("--axis", "must be auto, x, y or z");
}

void checkMesh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("bake: mesh has no triangles");
  if (mesh.corner_normals.size() != 3 * mesh.triangles.size())
    throw std::invalid_argument("bake: mesh has no corner normals (call computeCornerNormals)");
}

}  // namespace

std::string PlanarBakeSettings::canonical() const {
  static constexpr const char* kAxisNames[] = {"x", "y", "z"};
  return "planar r=" + std::to_string(resolution) + " l=" + std::to_string(layers) +
         " axis=" + (axis >= 0 && axis < 3 ? kAxisNames[axis] : "auto");
}

Box paddedBox(const TriangleMesh& mesh, int resolution) { return paddedBounds(mesh.bounds(), resolution); }

Box paddedBounds(const Box& bounds, int resolution) {
  const glm::vec3 size = bounds.size();
  const float largest = std::max({size.x, size.y, size.z});
  // 2.5 texels of the *padded* box: pad = 2.5 (largest + 2 pad) / resolution, solved for pad.
  const float texel_pad = 2.5f * largest / static_cast<float>(std::max(resolution - 5, 1));
  const float pad = std::max(texel_pad, 0.01f * largest);
  return {bounds.min - glm::vec3(pad), bounds.max + glm::vec3(pad)};
}

PlanarBakeResult bakePlanarInBox(const TriangleMesh& mesh, const PlanarBakeSettings& settings, const Box& box) {
  checkSettings(settings);
  checkMesh(mesh);
  return bakePlanarInBox(BakeMesh(mesh), settings, box);
}

PlanarBakeResult bakePlanarInBox(const BakeMesh& mesh, const PlanarBakeSettings& settings, const Box& box) {
  checkSettings(settings);
  checkMesh(mesh.mesh);
  const BakeInput in{mesh.rays, mesh.shading, box};
  const int axis = settings.axis >= 0 ? settings.axis : chooseAxis(in, settings.layers, settings.threads);
  GridBake bake = bakeAxis(in, axis, settings.resolution, settings.layers, settings.threads, settings.rows_done, true,
                           settings.ray_cache);
  PlanarBakeResult result;
  result.layers = std::move(bake.layers);
  result.box = box;
  result.lost_surface_fraction = bake.stats.lostFraction();
  result.max_depth_complexity = bake.stats.max_complexity;
  return result;
}

PlanarBakeResult bakePlanar(const TriangleMesh& mesh, const PlanarBakeSettings& settings) {
  checkSettings(settings);
  checkMesh(mesh);
  return bakePlanarInBox(mesh, settings, paddedBox(mesh, settings.resolution));
}

}  // namespace boxcast
