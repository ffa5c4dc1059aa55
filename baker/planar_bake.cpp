// Planar multi-layer heightfield bake (Policarpo & Oliveira, "Relief Mapping of Non-Height-Field
// Surface Details"; Risser, "True Impostors"). One Embree ray per texel along +axis collects every
// surface crossing in a single traversal: an intersection filter records each candidate hit and
// rejects it, so traversal continues to the far side of the box. (Re-casting from past the last hit
// costs one traversal per crossing plus one; measured here, the filter bakes a 256^2 sphere or
// torus about 1.4-1.5x faster, even though it cannot shorten the ray as hits are found.)
#include "baker/planar_bake.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "core/input_error.h"

namespace boxcast {
namespace {

constexpr int kAutoAxisResolution = 64;
constexpr double kAutoAxisTie = 1e-3;

struct Crossing {
  float t;
  uint32_t prim;
  float u, v;  // Embree barycentrics: p = (1-u-v) p0 + u p1 + v p2
};

// Embree hands the filter only the context pointer, so the context is the first member.
struct CrossingCollector {
  RTCIntersectContext context;
  std::vector<Crossing>* crossings;
};

void collectCrossing(const RTCFilterFunctionNArguments* args) {
  auto* collector = reinterpret_cast<CrossingCollector*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    // During the filter call tfar holds the candidate hit distance.
    collector->crossings->push_back({RTCRayN_tfar(args->ray, args->N, i), RTCHitN_primID(args->hit, args->N, i),
                                     RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)});
    args->valid[i] = 0;  // reject: keep traversing
  }
}

// The mesh as an Embree scene (robust mode: watertight at shared edges, so no ray slips through).
class RayScene {
 public:
  explicit RayScene(const TriangleMesh& mesh) : device_(rtcNewDevice(nullptr)) {
    if (!device_) throw std::runtime_error("Embree: cannot create device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.positions.size()));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(uint32_t), mesh.triangles.size()));
    if (!vertices || !indices) {
      rtcReleaseGeometry(geometry);
      release();
      throw std::runtime_error("Embree: cannot allocate geometry buffers");
    }
    std::copy_n(&mesh.positions[0].x, 3 * mesh.positions.size(), vertices);
    std::copy_n(&mesh.triangles[0].x, 3 * mesh.triangles.size(), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    if (const RTCError error = rtcGetDeviceError(device_); error != RTC_ERROR_NONE) {
      release();
      throw std::runtime_error("Embree: scene build failed (error " + std::to_string(error) + ")");
    }
  }
  ~RayScene() { release(); }
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  RTCScene scene() const { return scene_; }

 private:
  void release() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
  }
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

struct BakeStats {
  uint64_t crossings = 0;
  uint64_t lost = 0;
  int max_complexity = 0;

  void add(const BakeStats& other) {
    crossings += other.crossings;
    lost += other.lost;
    max_complexity = std::max(max_complexity, other.max_complexity);
  }
};

struct AxisBake {
  PlanarLayers layers;
  std::vector<uint8_t> covered;  // per (texel, pair): the ray has that interval
  BakeStats stats;
};

// What one bake of one axis needs to know about the mesh.
struct BakeInput {
  const TriangleMesh& mesh;
  const RayScene& rays;
  std::vector<glm::vec3> face_normal;  // unnormalised, CCW: points out of the mesh
  Box box;
};

glm::vec3 shadingNormal(const BakeInput& in, const Crossing& c) {
  const glm::vec3* n = &in.mesh.corner_normals[3 * static_cast<size_t>(c.prim)];
  const glm::vec3 mixed = (1.0f - c.u - c.v) * n[0] + c.u * n[1] + c.v * n[2];
  const float len = glm::length(mixed);
  return len > 0.0f ? mixed / len : glm::normalize(in.face_normal[c.prim]);
}

// Casts the ray of texel (i, j) and stores its intervals. The winding counter (entering where the
// face points against the ray) merges duplicate hits on shared edges and touching shells into one
// interval; an exit with nothing open, or an entry never closed (an open mesh), is lost surface.
BakeStats bakeTexel(const BakeInput& in, AxisBake& out, int i, int j, CrossingCollector& collector) {
  PlanarLayers& layers = out.layers;
  const int axis = layers.axis, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const glm::vec3 size = in.box.size();
  const float margin = 1e-3f * size[axis];  // start just outside the box

  RTCRayHit query{};
  float origin[3];
  origin[a1] = in.box.min[a1] + (static_cast<float>(i) + 0.5f) / static_cast<float>(layers.resolution) * size[a1];
  origin[a2] = in.box.min[a2] + (static_cast<float>(j) + 0.5f) / static_cast<float>(layers.resolution) * size[a2];
  origin[axis] = in.box.min[axis] - margin;
  float direction[3] = {0.0f, 0.0f, 0.0f};
  direction[axis] = 1.0f;
  query.ray.org_x = origin[0], query.ray.org_y = origin[1], query.ray.org_z = origin[2];
  query.ray.dir_x = direction[0], query.ray.dir_y = direction[1], query.ray.dir_z = direction[2];
  query.ray.tnear = 0.0f;
  query.ray.tfar = size[axis] + 2.0f * margin;
  query.ray.mask = 0xFFFFFFFFu;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;

  std::vector<Crossing>& crossings = *collector.crossings;
  crossings.clear();
  rtcIntersect1(in.rays.scene(), &collector.context, &query);
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) { return a.t < b.t; });

  const int pairs = layers.layer_count / 2;
  int winding = 0, intervals = 0, stray = 0;
  const Crossing* entry = nullptr;
  for (const Crossing& c : crossings) {
    const float facing = in.face_normal[c.prim][axis];
    if (facing == 0.0f) continue;  // edge-on: the ray grazes, it does not cross
    if (facing < 0.0f) {
      if (winding++ == 0) entry = &c;
      continue;
    }
    if (winding == 0) {
      ++stray;
      continue;
    }
    if (--winding > 0) continue;
    if (intervals < pairs) {
      const size_t at = layers.index(i, j, 2 * intervals);
      layers.depth[at] = (entry->t - margin) / size[axis];
      layers.depth[at + 1] = (c.t - margin) / size[axis];
      layers.normal[at] = shadingNormal(in, *entry);
      layers.normal[at + 1] = shadingNormal(in, c);
      out.covered[layers.index(i, j, 0) / 2 + intervals] = 1;
    }
    ++intervals;
  }
  if (winding > 0) ++stray;

  BakeStats stats;
  const int crossing_count = 2 * intervals + stray;
  stats.crossings = static_cast<uint64_t>(crossing_count);
  stats.lost = static_cast<uint64_t>(2 * std::max(0, intervals - pairs) + stray);
  stats.max_complexity = crossing_count;
  return stats;
}

// Empty pairs next to a covered texel mirror the neighbours' interval about its middle, so that
// bilinear filtering closes the interval half-way between the texel centres (planar_layers.h).
void dilateEmptyPairs(AxisBake& bake) {
  PlanarLayers& layers = bake.layers;
  const int r = layers.resolution, pairs = layers.layer_count / 2;
  const std::vector<float> depth = layers.depth;  // read the undilated values only
  const std::vector<glm::vec3> normal = layers.normal;
  // Edge neighbours first; diagonals only where no edge neighbour is covered (a corner).
  constexpr int kRings[2][4][2] = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}, {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}}};
  for (int j = 0; j < r; ++j)
    for (int i = 0; i < r; ++i)
      for (int k = 0; k < pairs; ++k) {
        if (bake.covered[layers.index(i, j, 0) / 2 + k]) continue;
        for (const auto& ring : kRings) {
          float entry = 0.0f, exit = 0.0f;
          glm::vec3 entry_normal(0.0f), exit_normal(0.0f);
          int found = 0;
          for (const auto& d : ring) {
            const int ni = i + d[0], nj = j + d[1];
            if (ni < 0 || nj < 0 || ni >= r || nj >= r || !bake.covered[layers.index(ni, nj, 0) / 2 + k]) continue;
            const size_t at = layers.index(ni, nj, 2 * k);
            entry += depth[at], exit += depth[at + 1];
            entry_normal += normal[at], exit_normal += normal[at + 1];
            ++found;
          }
          if (found == 0) continue;
          const float mid = 0.5f * (entry + exit) / static_cast<float>(found);
          const float half = 0.5f * (exit - entry) / static_cast<float>(found);
          const size_t at = layers.index(i, j, 2 * k);
          layers.depth[at] = mid + half;
          layers.depth[at + 1] = mid - half;
          layers.normal[at] = glm::length(entry_normal) > 0.0f ? glm::normalize(entry_normal) : glm::vec3(0.0f);
          layers.normal[at + 1] = glm::length(exit_normal) > 0.0f ? glm::normalize(exit_normal) : glm::vec3(0.0f);
          break;
        }
      }
}

AxisBake bakeAxis(const BakeInput& in, int axis, int resolution, int layer_count) {
  AxisBake bake;
  PlanarLayers& layers = bake.layers;
  layers.axis = axis;
  layers.resolution = resolution;
  layers.layer_count = layer_count;
  const size_t texels = static_cast<size_t>(resolution) * resolution;
  // Empty pairs start as (1, 0): inverted, so the inside test fails everywhere.
  layers.depth.resize(texels * layer_count);
  for (size_t t = 0; t < layers.depth.size(); ++t) layers.depth[t] = t % 2 == 0 ? 1.0f : 0.0f;
  layers.normal.assign(texels * layer_count, glm::vec3(0.0f));
  bake.covered.assign(texels * (layer_count / 2), 0);

  // Rows go to threads one at a time, so uneven rows (a silhouette's edge) balance themselves.
  std::atomic<int> next_row{0};
  const unsigned thread_count = std::max(1u, std::thread::hardware_concurrency());
  std::vector<BakeStats> thread_stats(thread_count);
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < thread_count; ++t)
    threads.emplace_back([&, t] {
      std::vector<Crossing> crossings;
      CrossingCollector collector{};
      rtcInitIntersectContext(&collector.context);
      collector.context.filter = collectCrossing;
      collector.crossings = &crossings;
      for (int j = next_row++; j < resolution; j = next_row++)
        for (int i = 0; i < resolution; ++i) thread_stats[t].add(bakeTexel(in, bake, i, j, collector));
    });
  for (std::thread& thread : threads) thread.join();
  for (const BakeStats& s : thread_stats) bake.stats.add(s);

  dilateEmptyPairs(bake);
  return bake;
}

double lostFraction(const BakeStats& stats) {
  return stats.crossings == 0 ? 0.0 : static_cast<double>(stats.lost) / static_cast<double>(stats.crossings);
}

// The axis that loses the least surface at a quick low resolution; on a tie, the axis along the
// smallest extent (the largest projected area, so the most texels cover the object).
int chooseAxis(const BakeInput& in, int layer_count) {
  double loss[3];
  for (int axis = 0; axis < 3; ++axis) loss[axis] = lostFraction(bakeAxis(in, axis, kAutoAxisResolution, layer_count).stats);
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

}  // namespace

std::string PlanarBakeSettings::canonical() const {
  static constexpr const char* kAxisNames[] = {"x", "y", "z"};
  return "planar r=" + std::to_string(resolution) + " l=" + std::to_string(layers) +
         " axis=" + (axis >= 0 && axis < 3 ? kAxisNames[axis] : "auto");
}

Box paddedBox(const TriangleMesh& mesh, int resolution) {
  const Box bounds = mesh.bounds();
  const glm::vec3 size = bounds.size();
  const float largest = std::max({size.x, size.y, size.z});
  // 2.5 texels of the *padded* box: pad = 2.5 (largest + 2 pad) / resolution, solved for pad.
  const float texel_pad = 2.5f * largest / static_cast<float>(std::max(resolution - 5, 1));
  const float pad = std::max(texel_pad, 0.01f * largest);
  return {bounds.min - glm::vec3(pad), bounds.max + glm::vec3(pad)};
}

PlanarBakeResult bakePlanar(const TriangleMesh& mesh, const PlanarBakeSettings& settings) {
  checkSettings(settings);
  if (mesh.triangles.empty()) throw std::invalid_argument("bakePlanar: mesh has no triangles");
  if (mesh.corner_normals.size() != 3 * mesh.triangles.size())
    throw std::invalid_argument("bakePlanar: mesh has no corner normals (call computeCornerNormals)");

  const RayScene rays(mesh);
  BakeInput in{mesh, rays, {}, paddedBox(mesh, settings.resolution)};
  in.face_normal.reserve(mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    in.face_normal.push_back(glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]));

  const int axis = settings.axis >= 0 ? settings.axis : chooseAxis(in, settings.layers);
  AxisBake bake = bakeAxis(in, axis, settings.resolution, settings.layers);

  PlanarBakeResult result;
  result.layers = std::move(bake.layers);
  result.box = in.box;
  result.lost_surface_fraction = lostFraction(bake.stats);
  result.max_depth_complexity = bake.stats.max_complexity;
  return result;
}

}  // namespace boxcast
