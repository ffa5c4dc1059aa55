#include "demo_scenes/neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/thread_pool.h"

namespace boxcast {

void NeighbourGrid::configure(const glm::vec3& lo, const glm::vec3& hi, float cell_size, uint64_t max_cells) {
  if (!(cell_size > 0.0f) || !std::isfinite(cell_size)) throw std::invalid_argument("grid cell size must be positive");
  const glm::vec3 extent = hi - lo;
  if (!(extent.x > 0.0f && extent.y > 0.0f && extent.z > 0.0f)) throw std::invalid_argument("grid box is empty");
  uint64_t cells = 1;
  glm::ivec3 dims;
  for (int a = 0; a < 3; ++a) {
    const double n = std::ceil(double(extent[a]) / double(cell_size));
    if (!(n <= double(max_cells))) throw std::invalid_argument("grid too fine for its box");
    dims[a] = std::max(1, int(n));
    cells *= uint64_t(dims[a]);
    if (cells > max_cells) throw std::invalid_argument("grid too fine for its box");
  }
  lo_ = lo;
  cell_size_ = cell_size;
  inverse_cell_ = 1.0f / cell_size;
  dims_ = dims;
  start_.assign(cells + 1, 0);
}

void NeighbourGrid::build(std::span<const glm::vec3> positions, ThreadPool* pool, unsigned workers) {
  const uint32_t n = uint32_t(positions.size());
  const size_t cells = start_.size() - 1;
  if (!pool) workers = 1;
  workers = std::max(1u, workers);
  cell_of_.resize(n);
  sorted_.resize(n);
  // Worker w counts the points of its slice per cell into counts_[w]; a prefix sum over (cell,
  // worker) turns the counts into each worker's first slot per cell; then each worker scatters its
  // slice with its own cursors. Slices are in index order and each worker goes through its slice
  // in order, so the result is the one stable counting sort, for any number of workers.
  counts_.resize(workers);
  auto count = [&](unsigned w) {
    std::vector<uint32_t>& c = counts_[w];
    c.assign(cells, 0u);
    for (uint32_t i = sliceBegin(n, workers, w), end = sliceBegin(n, workers, w + 1); i < end; ++i) {
      const uint32_t cell = cellOf(positions[i]);
      cell_of_[i] = cell;
      ++c[cell];
    }
  };
  if (workers > 1) pool->forEachWorker(workers, count); else count(0);
  uint32_t next = 0;
  for (size_t c = 0; c < cells; ++c) {
    start_[c] = next;
    for (unsigned w = 0; w < workers; ++w) {
      const uint32_t k = counts_[w][c];
      counts_[w][c] = next;  // now worker w's cursor in cell c
      next += k;
    }
  }
  start_[cells] = next;
  auto scatter = [&](unsigned w) {
    std::vector<uint32_t>& cursor = counts_[w];
    for (uint32_t i = sliceBegin(n, workers, w), end = sliceBegin(n, workers, w + 1); i < end; ++i)
      sorted_[cursor[cell_of_[i]]++] = i;
  };
  if (workers > 1) pool->forEachWorker(workers, scatter); else scatter(0);
}

std::vector<uint32_t> NeighbourGrid::neighbours(std::span<const glm::vec3> positions, uint32_t i,
                                                float radius) const {
  std::vector<uint32_t> out;
  const glm::vec3 p = positions[i];
  const float r2 = radius * radius;
  forEachRun(cellCoords(p), [&](uint32_t begin, uint32_t end) {
    for (uint32_t s = begin; s < end; ++s) {
      const uint32_t j = sorted_[s];
      const glm::vec3 d = positions[j] - p;
      if (j != i && glm::dot(d, d) < r2) out.push_back(j);
    }
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> bruteForceNeighbours(std::span<const glm::vec3> positions, uint32_t i, float radius) {
  std::vector<uint32_t> out;
  const float r2 = radius * radius;
  for (uint32_t j = 0; j < positions.size(); ++j) {
    const glm::vec3 d = positions[j] - positions[i];
    if (j != i && glm::dot(d, d) < r2) out.push_back(j);
  }
  return out;
}

}  // namespace boxcast
