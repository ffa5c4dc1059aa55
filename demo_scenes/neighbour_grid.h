// A uniform grid over a box for fixed-radius neighbour search: cells as wide as the search
// radius, so every neighbour of a point lies in its own cell or one of the 26 around it. Rebuilt
// from scratch by a counting sort (count per cell, exclusive prefix sum, scatter), which is O(n +
// cells), parallel, and stable: within a cell points keep their index order, so everything computed from the
// grid in cell order is the same on every run and thread count.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast {

class ThreadPool;

class NeighbourGrid {
 public:
  // Cells of side `cell_size` covering [lo, hi] (points outside are put in the nearest cell, so a
  // stray point is still found, only less cheaply). Throws std::invalid_argument when the box is
  // empty, the size not positive, or the grid would exceed max_cells.
  void configure(const glm::vec3& lo, const glm::vec3& hi, float cell_size, uint64_t max_cells = 1u << 26);

  // The counting sort of `positions` into cells, on `workers` workers of `pool` when given (the
  // same order for any number of them).
  void build(std::span<const glm::vec3> positions, ThreadPool* pool = nullptr, unsigned workers = 1);

  // Inline: the flock looks up a cell per boid, twice a step.
  glm::ivec3 cellCoords(const glm::vec3& p) const {
    glm::ivec3 c;
    for (int a = 0; a < 3; ++a) {
      const float f = (p[a] - lo_[a]) * inverse_cell_;
      // NaN and anything outside go to the nearest border cell.
      c[a] = f >= 0.0f ? std::min(int(std::min(f, 1e9f)), dims_[a] - 1) : 0;
    }
    return c;
  }
  uint32_t cellOf(const glm::vec3& p) const {
    const glm::ivec3 c = cellCoords(p);
    return cellIndex(c.x, c.y, c.z);
  }
  uint32_t cellIndex(int x, int y, int z) const { return uint32_t(x + dims_.x * (y + dims_.y * z)); }
  const glm::ivec3& dims() const { return dims_; }
  float cellSize() const { return cell_size_; }

  // Points in cell order: sorted()[cellStart(c) .. cellStart(c + 1)) are the indices in cell c.
  std::span<const uint32_t> sorted() const { return sorted_; }
  uint32_t cellStart(uint32_t cell) const { return start_[cell]; }
  // Of each point (by index), its cell.
  std::span<const uint32_t> cells() const { return cell_of_; }

  // Calls visit(begin, end) for each of the (up to) nine runs, empty ones included, of sorted()
  // that hold the 27 cells around cell coordinates c: rows along x are contiguous in cell order, so three cells make
  // one run.
  template <class Visit>
  void forEachRun(const glm::ivec3& c, Visit&& visit) const {
    const int x0 = c.x > 0 ? c.x - 1 : 0, x1 = c.x + 1 < dims_.x ? c.x + 1 : dims_.x - 1;
    for (int z = c.z - 1; z <= c.z + 1; ++z) {
      if (z < 0 || z >= dims_.z) continue;
      for (int y = c.y - 1; y <= c.y + 1; ++y) {
        if (y < 0 || y >= dims_.y) continue;
        const uint32_t begin = start_[cellIndex(x0, y, z)], end = start_[cellIndex(x1, y, z) + 1];
        visit(begin, end);  // empty runs too: a branch on emptiness mispredicts, a visit is cheap
      }
    }
  }

  // The indices j != i with |p_j - p_i| < radius (radius <= cellSize()), ascending. For tests
  // and tools; the flock walks the runs itself.
  std::vector<uint32_t> neighbours(std::span<const glm::vec3> positions, uint32_t i, float radius) const;

 private:
  glm::vec3 lo_{0.0f};
  float cell_size_ = 1.0f, inverse_cell_ = 1.0f;
  glm::ivec3 dims_{1};
  std::vector<uint32_t> start_;    // cells + 1 entries
  std::vector<uint32_t> cell_of_;  // per point
  std::vector<uint32_t> sorted_;   // point indices in cell order
  std::vector<std::vector<uint32_t>> counts_;  // per worker: its count, then its cursor, per cell
};

// The same set by testing every pair: what the grid must agree with.
std::vector<uint32_t> bruteForceNeighbours(std::span<const glm::vec3> positions, uint32_t i, float radius);

}  // namespace boxcast
