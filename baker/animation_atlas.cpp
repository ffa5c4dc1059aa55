#include "baker/animation_atlas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/input_error.h"
#include "core/triangle_mesh.h"

namespace boxcast {

TileGrid tileGridFor(int frame_count, int tile_resolution, int gutter) {
  TileGrid grid;
  grid.columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(frame_count)))));
  grid.rows = grid.columns;
  grid.tile_resolution = tile_resolution;
  grid.gutter = gutter;
  if (static_cast<long long>(grid.columns) * grid.pitch() > kMaxImageSide)
    throw InputError("--frame-count", std::to_string(frame_count) + " frames of " + std::to_string(tile_resolution) +
                                          " texels need an atlas wider than " + std::to_string(kMaxImageSide));
  return grid;
}

PlanarLayers packAtlas(const std::vector<const PlanarLayers*>& tiles, const TileGrid& grid) {
  if (tiles.empty() || static_cast<int>(tiles.size()) > grid.columns * grid.rows)
    throw std::invalid_argument("packAtlas: tile count does not fit the grid");
  const int layers = tiles[0]->layer_count, r = grid.tile_resolution, pitch = grid.pitch();
  const bool albedo = !tiles[0]->albedo.empty();
  // Cap flags where any frame has them (a frame without holes has none to copy).
  const bool caps = std::any_of(tiles.begin(), tiles.end(), [](const PlanarLayers* t) { return !t->cap.empty(); });
  PlanarLayers atlas;
  atlas.axis = tiles[0]->axis;
  atlas.resolution = grid.columns * pitch;
  atlas.layer_count = layers;
  const size_t n = atlas.texelCount() * layers;
  atlas.depth.resize(n);
  for (size_t t = 0; t < n; ++t) atlas.depth[t] = t % 2 == 0 ? 1.0f : 0.0f;
  atlas.normal.assign(n, glm::vec3(0.0f));
  if (albedo) atlas.albedo.assign(n, glm::vec3(kDefaultAlbedo));
  if (caps) atlas.cap.assign(n, 0);
  for (size_t f = 0; f < tiles.size(); ++f) {
    const PlanarLayers& tile = *tiles[f];
    if (tile.resolution != r || tile.layer_count != layers) throw std::invalid_argument("packAtlas: tile size differs");
    const int x0 = static_cast<int>(f % grid.columns) * pitch, y0 = static_cast<int>(f / grid.columns) * pitch;
    for (int y = 0; y < pitch; ++y)
      for (int x = 0; x < pitch; ++x) {
        const int i = std::clamp(x - grid.gutter, 0, r - 1), j = std::clamp(y - grid.gutter, 0, r - 1);
        for (int l = 0; l < layers; ++l) {
          const size_t to = atlas.index(x0 + x, y0 + y, l), from = tile.index(i, j, l);
          atlas.depth[to] = tile.depth[from];
          atlas.normal[to] = tile.normal[from];
          if (albedo) atlas.albedo[to] = tile.albedo[from];
          if (!tile.cap.empty()) atlas.cap[to] = tile.cap[from];
        }
      }
  }
  return atlas;
}

}  // namespace boxcast
