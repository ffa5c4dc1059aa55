#include "baker/layer_grid_bake.h"

#include <algorithm>
#include <array>
#include <thread>

namespace boxcast {

void BakeStats::add(const BakeStats& other) {
  crossings += other.crossings;
  lost += other.lost;
  max_complexity = std::max(max_complexity, other.max_complexity);
}

double BakeStats::lostFraction() const {
  return crossings == 0 ? 0.0 : static_cast<double>(lost) / static_cast<double>(crossings);
}

SurfaceShading::SurfaceShading(const TriangleMesh& m) : mesh(m), boundary_edges(boundaryEdgeCount(m)) {
  if (boundary_edges > 0) winding = std::make_unique<WindingNumber>(m);
  face_normal.reserve(mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    face_normal.push_back(
        glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]));
}

glm::vec3 SurfaceShading::normal(const Crossing& c) const {
  const glm::vec3* n = &mesh.corner_normals[3 * static_cast<size_t>(c.prim)];
  const glm::vec3 mixed = (1.0f - c.u - c.v) * n[0] + c.u * n[1] + c.v * n[2];
  const float len = glm::length(mixed);
  return len > 0.0f ? mixed / len : glm::normalize(face_normal[c.prim]);
}

GridBake::GridBake(int resolution, int layer_count, int axis, bool albedo, bool caps) {
  layers.axis = axis;
  layers.resolution = resolution;
  layers.layer_count = layer_count;
  const size_t n = layers.texelCount() * layer_count;
  layers.depth.resize(n);
  for (size_t t = 0; t < n; ++t) layers.depth[t] = t % 2 == 0 ? 1.0f : 0.0f;
  layers.normal.assign(n, glm::vec3(0.0f));
  if (albedo) layers.albedo.assign(n, glm::vec3(kDefaultAlbedo));
  if (caps) layers.cap.assign(n, 0);
  covered.assign(layers.texelCount() * (layer_count / 2), 0);
}

BakeStats storeIntervals(const SurfaceShading& shading, const RayIntervals& found, float t_offset, float depth_scale,
                         glm::vec3 normal_at_start, GridBake& out, int i, int j) {
  PlanarLayers& layers = out.layers;
  const int pairs = layers.layer_count / 2;
  const int intervals = static_cast<int>(found.intervals.size());
  for (int k = 0; k < std::min(intervals, pairs); ++k) {
    const RayIntervals::Interval& in = found.intervals[k];
    const size_t at = layers.index(i, j, 2 * k);
    layers.depth[at] = in.entry ? std::max(0.0f, (in.entry->t - t_offset) * depth_scale) : 0.0f;
    layers.depth[at + 1] = (in.exit->t - t_offset) * depth_scale;
    layers.normal[at] = in.entry ? shading.normal(*in.entry) : normal_at_start;
    layers.normal[at + 1] = shading.normal(*in.exit);
    if (!layers.albedo.empty()) {  // a grid made without colour (GridBake) takes none
      layers.albedo[at] = shading.albedo(in.entry ? *in.entry : *in.exit);
      layers.albedo[at + 1] = shading.albedo(*in.exit);
    }
    if (!layers.cap.empty()) {
      // An interval that starts inside (a cube map's centre) starts on no surface either: a view ray
      // only meets that side of it where the volume beside it is empty, which through an open
      // mesh's hole (a cube-map ray from the centre that leaves through it and meets nothing)
      // is a hole's, not a surface.
      layers.cap[at] = !in.entry || in.entry->cap ? kCapFlag : 0;
      layers.cap[at + 1] = in.exit->cap ? kCapFlag : 0;
    }
    out.covered[layers.index(i, j, 0) / 2 + k] = 1;
  }
  BakeStats stats;
  int crossing_count = found.stray;
  for (const RayIntervals::Interval& in : found.intervals) crossing_count += in.entry ? 2 : 1;
  int lost = found.stray;
  for (int k = pairs; k < intervals; ++k) lost += found.intervals[k].entry ? 2 : 1;
  stats.crossings = static_cast<uint64_t>(crossing_count);
  stats.lost = static_cast<uint64_t>(lost);
  stats.max_complexity = crossing_count;
  return stats;
}

namespace {

struct TexelIntervals {
  int count = 0;
  float entry[4], exit[4];
  glm::vec3 normal[8], albedo[8];
  uint8_t cap[8];
};

}  // namespace

void matchLayerSlots(GridBake& bake) {
  PlanarLayers& layers = bake.layers;
  const int r = layers.resolution, pairs = layers.layer_count / 2;
  if (pairs < 2) return;
  const bool has_albedo = !layers.albedo.empty(), has_caps = !layers.cap.empty();
  // Every assignment of up to `pairs` intervals to slots: interval k goes to slot permutation[k].
  std::vector<std::array<int, 4>> permutations;
  std::array<int, 4> p = {0, 1, 2, 3};
  do {
    permutations.push_back(p);
  } while (std::next_permutation(p.begin(), p.begin() + pairs));
  const auto covered = [&](int i, int j, int slot) { return bake.covered[layers.index(i, j, 0) / 2 + slot] != 0; };
  for (int sweep = 0; sweep < 2; ++sweep)
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < r; ++i) {
        TexelIntervals t;
        for (int s = 0; s < pairs; ++s) {
          if (!covered(i, j, s)) continue;
          const size_t at = layers.index(i, j, 2 * s);
          t.entry[t.count] = layers.depth[at];
          t.exit[t.count] = layers.depth[at + 1];
          for (int e = 0; e < 2; ++e) {
            t.normal[2 * t.count + e] = layers.normal[at + e];
            if (has_albedo) t.albedo[2 * t.count + e] = layers.albedo[at + e];
            if (has_caps) t.cap[2 * t.count + e] = layers.cap[at + e];
          }
          ++t.count;
        }
        if (t.count == 0) continue;
        // Neighbours already placed: left and up on the first sweep, all four on the second.
        const int offsets[4][2] = {{-1, 0}, {0, -1}, {1, 0}, {0, 1}};
        int best = -1, best_score = 0;
        for (size_t q = 0; q < permutations.size(); ++q) {
          int score = 0;
          for (int n = 0; n < (sweep == 0 ? 2 : 4); ++n) {
            const int ni = i + offsets[n][0], nj = j + offsets[n][1];
            if (ni < 0 || nj < 0 || ni >= r || nj >= r) continue;
            for (int k = 0; k < t.count; ++k) {
              const int slot = permutations[q][k];
              if (!covered(ni, nj, slot)) continue;
              const size_t at = layers.index(ni, nj, 2 * slot);
              const bool overlap = t.entry[k] <= layers.depth[at + 1] && layers.depth[at] <= t.exit[k];
              score += overlap ? 2 : -1;
            }
          }
          // Ties keep the first: the order the texel holds (near to far before the first sweep).
          if (best < 0 || score > best_score) best = int(q), best_score = score;
        }
        for (int s = 0; s < pairs; ++s) {
          const size_t at = layers.index(i, j, 2 * s);
          layers.depth[at] = 1.0f, layers.depth[at + 1] = 0.0f;
          layers.normal[at] = layers.normal[at + 1] = glm::vec3(0.0f);
          if (has_caps) layers.cap[at] = layers.cap[at + 1] = 0;
          bake.covered[layers.index(i, j, 0) / 2 + s] = 0;
        }
        for (int k = 0; k < t.count; ++k) {
          const int s = permutations[size_t(best)][k];
          const size_t at = layers.index(i, j, 2 * s);
          layers.depth[at] = t.entry[k], layers.depth[at + 1] = t.exit[k];
          for (int e = 0; e < 2; ++e) {
            layers.normal[at + e] = t.normal[2 * k + e];
            if (has_albedo) layers.albedo[at + e] = t.albedo[2 * k + e];
            if (has_caps) layers.cap[at + e] = t.cap[2 * k + e];
          }
          bake.covered[layers.index(i, j, 0) / 2 + s] = 1;
        }
      }
}

void dilateEmptyPairs(GridBake& bake) {
  PlanarLayers& layers = bake.layers;
  const int r = layers.resolution, pairs = layers.layer_count / 2;
  const std::vector<float> depth = layers.depth;  // read the undilated values only
  const std::vector<glm::vec3> normal = layers.normal;
  const std::vector<glm::vec3> albedo = layers.albedo;
  const std::vector<uint8_t> cap = layers.cap;
  const bool has_albedo = !albedo.empty(), has_caps = !cap.empty();
  // Edge neighbours first; diagonals only where no edge neighbour is covered (a corner).
  constexpr int kRings[2][4][2] = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}, {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}}};
  for (int j = 0; j < r; ++j)
    for (int i = 0; i < r; ++i)
      for (int k = 0; k < pairs; ++k) {
        if (bake.covered[layers.index(i, j, 0) / 2 + k]) continue;
        for (const auto& ring : kRings) {
          float entry = 0.0f, exit = 0.0f;
          glm::vec3 entry_normal(0.0f), exit_normal(0.0f), entry_albedo(0.0f), exit_albedo(0.0f);
          int found = 0, entry_caps = 0, exit_caps = 0;
          for (const auto& d : ring) {
            const int ni = i + d[0], nj = j + d[1];
            if (ni < 0 || nj < 0 || ni >= r || nj >= r || !bake.covered[layers.index(ni, nj, 0) / 2 + k]) continue;
            const size_t at = layers.index(ni, nj, 2 * k);
            entry += depth[at], exit += depth[at + 1];
            entry_normal += normal[at], exit_normal += normal[at + 1];
            if (has_albedo) entry_albedo += albedo[at], exit_albedo += albedo[at + 1];
            if (has_caps) entry_caps += cap[at], exit_caps += cap[at + 1];
            ++found;
          }
          if (found == 0) continue;
          const float count = static_cast<float>(found);
          const float mid = 0.5f * (entry + exit) / count;
          const float half = 0.5f * (exit - entry) / count;
          const size_t at = layers.index(i, j, 2 * k);
          layers.depth[at] = mid + half;
          layers.depth[at + 1] = mid - half;
          layers.normal[at] = glm::length(entry_normal) > 0.0f ? glm::normalize(entry_normal) : glm::vec3(0.0f);
          layers.normal[at + 1] = glm::length(exit_normal) > 0.0f ? glm::normalize(exit_normal) : glm::vec3(0.0f);
          if (has_albedo) {
            layers.albedo[at] = entry_albedo / count;
            layers.albedo[at + 1] = exit_albedo / count;
          }
          // The neighbours' mean (filtering blends the flag like the depth it closes).
          if (has_caps) {
            layers.cap[at] = static_cast<uint8_t>((entry_caps + found / 2) / found);
            layers.cap[at + 1] = static_cast<uint8_t>((exit_caps + found / 2) / found);
          }
          break;
        }
      }
}

void flagSides(GridBake& bake, const RayScene& rays, const TexelPoint& point, int threads) {
  PlanarLayers& layers = bake.layers;
  if (layers.cap.empty()) return;
  constexpr int kDepthSamples = 6;  // across the neighbour's interval: 3 in the entry's half, 3 in the exit's
  const int r = layers.resolution, pairs = layers.layer_count / 2;
  const auto covered = [&](int i, int j, int k) { return bake.covered[layers.index(i, j, 0) / 2 + k] != 0; };
  const auto insideAt = [&](int i, int j, float depth) {
    for (int k = 0; k < pairs; ++k)
      if (covered(i, j, k) && layers.depth[layers.index(i, j, 2 * k)] <= depth &&
          depth <= layers.depth[layers.index(i, j, 2 * k + 1)])
        return true;
    return false;
  };
  // The neighbours dilateEmptyPairs mirrors: edge neighbours, else diagonal ones.
  constexpr int kRings[2][4][2] = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}, {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}}};
  std::vector<uint8_t> flags = layers.cap;  // written per texel, read from `layers` only
  BakeStats unused;
  forEachTexel(
      r, threads,
      [&](int i, int j, CrossingCollector&) {
        for (int k = 0; k < pairs; ++k) {
          if (covered(i, j, k)) continue;
          const size_t at = layers.index(i, j, 2 * k);
          bool any = false;  // a covered neighbour in the ring
          bool cast[2] = {false, false}, surface[2] = {false, false};  // per half: entry, exit
          for (const auto& ring : kRings) {
            for (const auto& d : ring) {
              const int ni = i + d[0], nj = j + d[1];
              if (ni < 0 || nj < 0 || ni >= r || nj >= r || !covered(ni, nj, k)) continue;
              any = true;
              const float entry = layers.depth[layers.index(ni, nj, 2 * k)];
              const float exit = layers.depth[layers.index(ni, nj, 2 * k + 1)];
              for (int s = 0; s < kDepthSamples; ++s) {
                const int half = 2 * s < kDepthSamples ? 0 : 1;
                if (surface[half]) continue;
                const float depth = entry + (exit - entry) * (static_cast<float>(s) + 0.5f) / kDepthSamples;
                if (insideAt(i, j, depth)) continue;  // no side there: the volume goes on
                const glm::vec3 from = point(ni, nj, depth);
                cast[half] = true;
                surface[half] = firstHit(rays, from, point(i, j, depth) - from, 1.0f) >= 0.0f;
              }
            }
            if (any) break;
          }
          for (int half = 0; half < 2; ++half)
            if (!any) flags[at + size_t(half)] = kCapFlag;
            else if (cast[half]) flags[at + size_t(half)] = surface[half] ? 0 : kCapFlag;
        }
        return BakeStats{};
      },
      unused);
  layers.cap = std::move(flags);
}

void dropUnusedCaps(std::span<PlanarLayers> grids) {
  for (const PlanarLayers& g : grids)
    if (std::any_of(g.cap.begin(), g.cap.end(), [](uint8_t c) { return c != 0; })) return;
  for (PlanarLayers& g : grids) g.cap.clear();
}

void forEachTexel(int resolution, int threads, const std::function<BakeStats(int, int, CrossingCollector&)>& texel,
                  BakeStats& stats, std::atomic<int>* rows_done) {
  std::atomic<int> next_row{0};
  const int thread_count = std::max(1, std::min(bakeThreads(threads), resolution));
  std::vector<BakeStats> thread_stats(thread_count);
  std::vector<std::thread> pool;
  for (int t = 0; t < thread_count; ++t)
    pool.emplace_back([&, t] {
      CrossingCollector collector;
      for (int j = next_row++; j < resolution; j = next_row++) {
        for (int i = 0; i < resolution; ++i) thread_stats[t].add(texel(i, j, collector));
        if (rows_done) ++*rows_done;
      }
    });
  for (std::thread& thread : pool) thread.join();
  for (const BakeStats& s : thread_stats) stats.add(s);
}

bool BakeRayCache::begin(const std::vector<double>& key, int rows, int resolution) {
  const bool complete = key == key_ && rows_.size() == size_t(rows) &&
                        std::all_of(rows_.begin(), rows_.end(),
                                    [&](const Row& r) { return r.stray.size() == size_t(resolution); });
  if (complete) {
    ++replayed_bakes_;
    return true;
  }
  key_ = key;
  rows_.assign(size_t(rows), Row{});
  return false;
}

void BakeRayCache::record(int row, const RayIntervals& found) {
  Row& r = rows_[size_t(row)];
  for (const RayIntervals::Interval& in : found.intervals)
    r.intervals.push_back({in.entry ? *in.entry : Crossing{}, *in.exit, in.entry != nullptr});
  r.first.push_back(uint32_t(r.intervals.size()));
  r.stray.push_back(found.stray);
}

void BakeRayCache::replay(int row, int i, RayIntervals& out) const {
  const Row& r = rows_[size_t(row)];
  out.intervals.clear();
  out.stray = r.stray[size_t(i)];
  for (uint32_t k = r.first[size_t(i)]; k < r.first[size_t(i) + 1]; ++k)
    out.intervals.push_back({r.intervals[k].has_entry ? &r.intervals[k].entry : nullptr, &r.intervals[k].exit});
}

int bakeThreads(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace boxcast
