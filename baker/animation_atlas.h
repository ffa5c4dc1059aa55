// Frames of an animation laid into one atlas per image (core/pack.h TileGrid; uv mapping in
// shaders/shared/animation.h), with gutters that replicate each tile's edge texels.
#pragma once

#include <vector>

#include "core/pack.h"

namespace boxcast {

inline constexpr int kAtlasGutter = 4;  // texels: mip levels 0..2 keep >= 1 gutter texel

// Square grid for `frame_count` tiles of `tile_resolution` texels.
TileGrid tileGridFor(int frame_count, int tile_resolution, int gutter = kAtlasGutter);

// One grid holding every tile (all of tile_resolution^2 texels, same layer count). Gutter texels
// copy the nearest edge texel of their own tile (clamp), so bilinear filtering at a tile's edge
// sees exactly what clamp-to-edge would; spare tiles are empty (inverted pairs).
PlanarLayers packAtlas(const std::vector<const PlanarLayers*>& tiles, const TileGrid& grid);

}  // namespace boxcast
