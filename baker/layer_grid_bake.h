// What the planar and cube bakes share: a grid of layer pairs filled texel by texel from the
// intervals of one ray each, the loss accounting, the silhouette dilation, and the row-parallel
// loop over texels.
#pragma once

#include <atomic>
#include <functional>

#include <memory>
#include <span>

#include "baker/ray_scene.h"
#include "baker/winding_number.h"
#include "core/planar_layers.h"

namespace boxcast {

struct BakeStats {
  uint64_t crossings = 0;
  uint64_t lost = 0;
  int max_complexity = 0;

  void add(const BakeStats& other);
  double lostFraction() const;
};

// The surface seen by the bake rays: shading normal and albedo at a crossing.
struct SurfaceShading {
  const TriangleMesh& mesh;
  std::vector<glm::vec3> face_normal;  // unnormalised, CCW: points out of the mesh
  size_t boundary_edges = 0;               // 0: closed
  std::unique_ptr<WindingNumber> winding;  // open meshes: the inside rule where rays pass a hole

  explicit SurfaceShading(const TriangleMesh& mesh);
  glm::vec3 normal(const Crossing& c) const;
  glm::vec3 albedo(const Crossing& c) const { return mesh.albedoAt(c.prim, c.u, c.v); }
};

// A mesh as the bakes cast rays into it: its ray scene and its shading, built once per mesh and
// shared by the planar bake, the cube map's centre search and bake, any larger re-bake and the bake
// report (each built its own before, four Embree scenes and three shadings a bake).
struct BakeMesh {
  explicit BakeMesh(const TriangleMesh& m) : mesh(m), rays(m), shading(m) {}
  const TriangleMesh& mesh;
  RayScene rays;
  SurfaceShading shading;
};

struct GridBake {
  PlanarLayers layers;
  std::vector<uint8_t> covered;  // per (texel, pair): the ray has that interval
  BakeStats stats;

  // Empty pairs start as (1, 0): inverted, so the inside test fails everywhere. `caps`: the grid
  // keeps cap flags (an open mesh's bake; PlanarLayers::cap), dropped by dropUnusedCaps if none is set.
  GridBake(int resolution, int layer_count, int axis, bool albedo, bool caps = false);
};

// Stores the intervals of texel (i, j): depth = (t - t_offset) * depth_scale (an interval that
// starts inside the mesh starts at depth 0) and returns that ray's loss accounting. `normal_at_start`
// shades an interval that starts inside (there is no crossing there).
BakeStats storeIntervals(const SurfaceShading& shading, const RayIntervals& found, float t_offset, float depth_scale,
                         glm::vec3 normal_at_start, GridBake& out, int i, int j);

// Puts each texel's intervals into the pair slots its neighbours hold the same surfaces in, so that
// bilinear filtering interpolates a surface with itself. Sorted near to far, a texel in front of
// which a leg starts holds (leg, body) where its neighbour holds (body, -): filtering slot 0 between
// them sweeps a phantom sheet from the leg to the body ("skirts" in bands beside every part in front
// of another). Matched, the neighbour's body moves to slot 1 and its slot 0 closes the leg's
// silhouette half way, as at any edge. The inside test is a union over pairs, so any order of slots
// draws the same volume at the texels themselves. Greedy: texels in scanline order, each taking the
// assignment of its intervals to slots that overlaps the most of its left and upper neighbours' and
// splits the fewest (covered in both, disjoint in depth), then a second sweep against all four.
void matchLayerSlots(GridBake& bake);

// Empty pairs next to a covered texel mirror the neighbours' interval about its middle, so that
// bilinear filtering closes the interval half-way between the texel centres (planar_layers.h).
void dilateEmptyPairs(GridBake& bake);

// The model-space point of texel (i, j) of a grid at `depth` (its depth units) on the texel's ray.
using TexelPoint = std::function<glm::vec3(int i, int j, float depth)>;

// The cap flags of the sides dilateEmptyPairs closes (after it; grids with caps only). Where a
// texel's slot is empty beside a covered neighbour, filtering closes the neighbour's interval
// half-way between them: a side along the bake ray, which stands for a surface the rays run beside,
// not for the interval's entry or exit (whose flags the mirror copied). Each half of the side (the
// entry's, the exit's) is a surface where a segment from the neighbour's ray to this texel's, at
// one of a few depths in that half, crosses a triangle, and a cap where none does (the winding
// number's edge over a hole in a wall along the ray). The search reads these flags wherever such
// a texel is among the four it filters (raycast.h, planarCapAt). An empty slot with no covered
// neighbour is a cap: a cube map's search reads it across a seam, where the face the ray leaves has
// nothing (cube_raycast.h, cubeCapAcross).
void flagSides(GridBake& bake, const RayScene& rays, const TexelPoint& point, int threads);

// Clears the grids' cap flags when no layer of any of them is a cap, so that the pack holds none
// and the runtime draws it as a closed mesh's (the grids of one representation: a cube map's faces).
void dropUnusedCaps(std::span<PlanarLayers> grids);

// Runs texel(i, j, collector) for every texel of a resolution^2 grid on `threads` threads (rows
// handed out one at a time, so uneven rows balance themselves); `rows_done` counts finished rows.
void forEachTexel(int resolution, int threads, const std::function<BakeStats(int, int, CrossingCollector&)>& texel,
                  BakeStats& stats, std::atomic<int>* rows_done = nullptr);

// The intervals of every ray of one grid bake, kept so that a later bake of the same mesh with the
// same rays (the growth's step to more or fewer layers at one resolution: bake_pack.cpp) stores
// them again instead of casting them. A ray's intervals do not depend on the layer count, only
// what storeIntervals keeps of them does, so the re-bake is the same as one that casts.
class BakeRayCache {
 public:
  // Starts a bake of `rows` rows of `resolution` texels whose rays `key` names (the mesh, the
  // direction or centre, the resolution, the box): true when the cache holds those very rays, to
  // replay; otherwise it is emptied, to record them.
  bool begin(const std::vector<double>& key, int rows, int resolution);
  // Texel by texel along a row, as one thread bakes a row (forEachTexel).
  void record(int row, const RayIntervals& found);
  // Texel i of a recorded row; `out` points into the cache.
  void replay(int row, int i, RayIntervals& out) const;
  int replayedBakes() const { return replayed_bakes_; }  // begin() calls that found their rays

 private:
  struct Interval {
    Crossing entry, exit;
    bool has_entry;
  };
  struct Row {
    std::vector<Interval> intervals;
    std::vector<uint32_t> first{0};  // per texel + 1: its intervals in intervals[first[i], first[i + 1])
    std::vector<int> stray;
  };
  std::vector<double> key_;
  std::vector<Row> rows_;
  int replayed_bakes_ = 0;
};

// Threads for one bake when the caller says 0: every core.
int bakeThreads(int requested);

}  // namespace boxcast
