// Cube-map spherical depth bake: per face texel one Embree ray from the centre through the texel
// centre collects every crossing (ray_scene.h). The ray's starting winding (exits minus entries
// along the whole ray, for a closed mesh) tells whether the centre is inside, so the first pair
// starts at 0 there and at the first entry otherwise (the hole of a torus).
#include "baker/cube_bake.h"

#include <algorithm>
#include <cmath>

#include "baker/layer_grid_bake.h"
#include "core/input_error.h"
#include "shaders/shared/cube_raycast.h"

namespace boxcast {
namespace {

constexpr int kCentreSearchResolution = 8;
constexpr double kCentreTie = 1e-3;

float radiusFrom(const Box& box, glm::vec3 centre) {
  float radius = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 corner((k & 1) ? box.max.x : box.min.x, (k & 2) ? box.max.y : box.min.y,
                           (k & 4) ? box.max.z : box.min.z);
    radius = std::max(radius, glm::length(corner - centre));
  }
  return radius * 1.0001f;  // corners themselves stay below 1
}

struct CubeBake {
  CubeLayers cube;
  BakeStats stats;
};

// `albedo` false bakes no colour (the centre search only counts what is lost).
// `cache`: records the rays, or replays them (BakeRayCache).
CubeBake bakeFrom(const RayScene& rays, const SurfaceShading& shading, const Box& box, glm::vec3 centre,
                  int resolution, int layer_count, int threads, std::atomic<int>* rows_done, bool albedo,
                  BakeRayCache* cache = nullptr) {
  CubeBake out;
  const bool replay = cache && cache->begin({double(reinterpret_cast<uintptr_t>(&shading)), centre.x, centre.y,
                                             centre.z, double(resolution), box.min.x, box.min.y, box.min.z,
                                             box.max.x, box.max.y, box.max.z},
                                            kCubeFaces * resolution, resolution);
  CubeLayers& cube = out.cube;
  cube.centre = centre;
  cube.radius = radiusFrom(box, centre);
  cube.resolution = resolution;
  cube.layer_count = layer_count;
  for (int face = 0; face < kCubeFaces; ++face) {
    GridBake bake(resolution, layer_count, 0, albedo, shading.winding != nullptr);
    forEachTexel(
        resolution, threads,
        [&](int i, int j, CrossingCollector& collector) {
          const glm::vec2 uv((static_cast<float>(i) + 0.5f) / static_cast<float>(resolution),
                             (static_cast<float>(j) + 0.5f) / static_cast<float>(resolution));
          const glm::vec3 dir = glm::normalize(shader::cubeDirection(face, uv));
          // Re-cast offsets (castIntervals): a thousandth of a texel across the ray, two ways.
          const glm::vec3 across = glm::normalize(glm::cross(dir, std::abs(dir.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
          const glm::vec3 across2 = glm::cross(dir, across);
          const float step = 2e-3f * cube.radius / static_cast<float>(resolution);
          const glm::vec3 nudge[2] = {step * (across + 0.618f * across2), step * (across2 - 0.618f * across)};
          thread_local RayIntervals found;
          if (replay) {
            cache->replay(face * resolution + j, i, found);
          } else {
            // Depth is radial over the radius: its cell at this resolution is radius / resolution.
            castIntervals(rays, collector, shading.face_normal,
                          {centre, dir, cube.radius, nudge, 2, true, shading.winding.get(),
                           kSurfaceShellCells * cube.radius / static_cast<float>(resolution)},
                          found);
            if (cache) cache->record(face * resolution + j, found);
          }
          return storeIntervals(shading, found, 0.0f, 1.0f / cube.radius, -dir, bake, i, j);
        },
        out.stats, rows_done);
    matchLayerSlots(bake);
    dilateEmptyPairs(bake);
    flagSides(bake, rays, [&](int i, int j, float depth) {
      const glm::vec2 uv((static_cast<float>(i) + 0.5f) / static_cast<float>(resolution),
                         (static_cast<float>(j) + 0.5f) / static_cast<float>(resolution));
      return centre + depth * cube.radius * glm::normalize(shader::cubeDirection(face, uv));
    }, threads);
    cube.faces[face] = std::move(bake.layers);
  }
  dropUnusedCaps(cube.faces);  // the faces are drawn as one array: all keep their flags, or none
  return out;
}

void checkSettings(const CubeBakeSettings& settings) {
  if (settings.resolution < 1 || settings.resolution > 8192)
    throw InputError("--cube-resolution", std::to_string(settings.resolution) + " is outside 1..8192");
  if (settings.layers < 2 || settings.layers > 8 || settings.layers % 2 != 0)
    throw InputError("--layers", std::to_string(settings.layers) + " must be even, 2..8");
}

}  // namespace

std::string CubeBakeSettings::canonical() const {
  std::string text = "cube r=" + std::to_string(resolution) + " l=" + std::to_string(layers);
  if (centre) text += " centre=" + std::to_string(centre->x) + "," + std::to_string(centre->y) + "," + std::to_string(centre->z);
  return text;
}

glm::vec3 chooseCubeCentre(const TriangleMesh& mesh, const Box& box, int layers, int threads) {
  return chooseCubeCentre(BakeMesh(mesh), box, layers, threads);
}

glm::vec3 chooseCubeCentre(const BakeMesh& bake_mesh, const Box& box, int layers, int threads) {
  const TriangleMesh& mesh = bake_mesh.mesh;
  std::vector<glm::vec3> candidates = {box.centre()};
  glm::vec3 centroid(0.0f);
  for (const glm::vec3& p : mesh.positions) centroid += p;
  candidates.push_back(centroid / static_cast<float>(std::max<size_t>(mesh.positions.size(), 1)));
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0)
          candidates.push_back(box.centre() + 0.25f * glm::vec3(x, y, z) * box.size());
  glm::vec3 best = candidates[0];
  double best_loss = 2.0;
  for (const glm::vec3& c : candidates) {
    const double loss =
        bakeFrom(bake_mesh.rays, bake_mesh.shading, box, c, kCentreSearchResolution, layers, threads, nullptr, false)
            .stats.lostFraction();
    const bool nearer = glm::length(c - box.centre()) < glm::length(best - box.centre());
    if (loss < best_loss - kCentreTie || (loss <= best_loss + kCentreTie && nearer)) {
      best = c;
      best_loss = std::min(best_loss, loss);
    }
  }
  return best;
}

CubeBakeResult bakeCube(const TriangleMesh& mesh, const CubeBakeSettings& settings, const Box& box) {
  checkSettings(settings);
  if (mesh.triangles.empty() || mesh.corner_normals.size() != 3 * mesh.triangles.size())
    throw std::invalid_argument("bakeCube: mesh has no triangles or no corner normals");
  return bakeCube(BakeMesh(mesh), settings, box);
}

CubeBakeResult bakeCube(const BakeMesh& mesh, const CubeBakeSettings& settings, const Box& box) {
  checkSettings(settings);
  if (mesh.mesh.triangles.empty() || mesh.mesh.corner_normals.size() != 3 * mesh.mesh.triangles.size())
    throw std::invalid_argument("bakeCube: mesh has no triangles or no corner normals");
  const glm::vec3 centre = settings.centre ? *settings.centre : chooseCubeCentre(mesh, box, settings.layers, settings.threads);
  CubeBake bake = bakeFrom(mesh.rays, mesh.shading, box, centre, settings.resolution, settings.layers, settings.threads,
                           settings.rows_done, true, settings.ray_cache);
  CubeBakeResult result;
  result.cube = std::move(bake.cube);
  result.lost_surface_fraction = bake.stats.lostFraction();
  result.max_depth_complexity = bake.stats.max_complexity;
  return result;
}

}  // namespace boxcast
