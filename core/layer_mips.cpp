// Depth-aware mip levels (rule in layer_mips.h).
#include "core/layer_mips.h"

#include <algorithm>
#include <stdexcept>

namespace boxcast {

PlanarLayers downsampleLayers(const PlanarLayers& child) {
  if (child.resolution < 2 || child.resolution % 2 != 0)
    throw std::invalid_argument("downsampleLayers: resolution must be even");
  // Check the arrays before reading them: writePack builds mips before it writes (and checks) any
  // image, so a malformed grid must be refused here, not read past its end.
  const size_t child_n = child.texelCount() * size_t(child.layer_count);
  if (child.depth.size() != child_n || child.normal.size() != child_n ||
      (!child.albedo.empty() && child.albedo.size() != child_n))
    throw std::invalid_argument("downsampleLayers: layer arrays have the wrong size");
  PlanarLayers parent;
  parent.axis = child.axis;
  parent.resolution = child.resolution / 2;
  parent.layer_count = child.layer_count;
  const size_t n = parent.texelCount() * parent.layer_count;
  parent.depth.assign(n, 0.0f);
  parent.normal.assign(n, glm::vec3(0.0f));
  const bool has_albedo = !child.albedo.empty();
  if (has_albedo) parent.albedo.assign(n, glm::vec3(0.0f));
  const int pairs = child.layer_count / 2;
  for (int j = 0; j < parent.resolution; ++j)
    for (int i = 0; i < parent.resolution; ++i) {
      const int ci[4] = {2 * i, 2 * i + 1, 2 * i, 2 * i + 1};
      const int cj[4] = {2 * j, 2 * j, 2 * j + 1, 2 * j + 1};
      for (int k = 0; k < pairs; ++k) {
        float entry_min = 2.0f, exit_max = -1.0f, entry_sum = 0.0f, exit_sum = 0.0f;
        int covered = 0;
        glm::vec3 normal_sum[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
        glm::vec3 albedo_covered[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
        glm::vec3 albedo_all[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
        for (int c = 0; c < 4; ++c) {
          const size_t at = child.index(ci[c], cj[c], 2 * k);
          const float entry = child.depth[at], exit = child.depth[at + 1];
          entry_sum += entry;
          exit_sum += exit;
          const bool is_covered = entry <= exit;
          if (is_covered) {
            ++covered;
            entry_min = std::min(entry_min, entry);
            exit_max = std::max(exit_max, exit);
          }
          for (int e = 0; e < 2; ++e) {
            normal_sum[e] += child.normal[at + e];
            if (has_albedo) {
              albedo_all[e] += child.albedo[at + e];
              if (is_covered) albedo_covered[e] += child.albedo[at + e];
            }
          }
        }
        const size_t out = parent.index(i, j, 2 * k);
        parent.depth[out] = covered > 0 ? entry_min : 0.25f * entry_sum;
        parent.depth[out + 1] = covered > 0 ? exit_max : 0.25f * exit_sum;
        for (int e = 0; e < 2; ++e) {
          const float len = glm::length(normal_sum[e]);
          parent.normal[out + e] = len > 1e-6f ? normal_sum[e] / len : glm::vec3(0.0f);
          if (has_albedo)
            parent.albedo[out + e] = covered > 0 ? albedo_covered[e] / static_cast<float>(covered) : 0.25f * albedo_all[e];
        }
      }
    }
  return parent;
}

int mipLevelCount(int resolution, int max_levels) {
  int levels = 1;
  while (resolution >= 2 && resolution % 2 == 0 && (max_levels <= 0 || levels < max_levels)) {
    resolution /= 2;
    ++levels;
  }
  return levels;
}

void buildLayerMips(PlanarLayers& grid, int max_levels) {
  grid.mips.clear();
  const int levels = mipLevelCount(grid.resolution, max_levels);
  for (int level = 1; level < levels; ++level) {
    const PlanarLayers& child = level == 1 ? grid : grid.mips.back();
    PlanarLayers parent = downsampleLayers(child);
    grid.mips.push_back(std::move(parent));
  }
}

}  // namespace boxcast
