#include "core/frame_bounds.h"

#include <algorithm>

namespace boxcast {
namespace {

// One frame's tile at texel origin (x0, y0), in layer space.
FrameBounds tileBounds(const PlanarLayers& atlas, const TileGrid& tiles, int x0, int y0) {
  const int pitch = tiles.pitch(), pairs = atlas.layer_count / 2;
  float depth_lo = 1.0f, depth_hi = 0.0f;
  glm::ivec2 covered_lo(pitch), covered_hi(-1);  // texels of the tile, gutter included
  for (int y = 0; y < pitch && y0 + y < atlas.resolution; ++y)
    for (int x = 0; x < pitch && x0 + x < atlas.resolution; ++x)
      for (int k = 0; k < pairs; ++k) {
        const size_t at = atlas.index(x0 + x, y0 + y, 2 * k);
        const float entry = atlas.depth[at], exit = atlas.depth[at + 1];
        // A non-finite depth opens the range to the whole box (min and max would skip a NaN).
        depth_lo = entry == entry ? std::min(depth_lo, entry) : 0.0f;
        depth_hi = exit == exit ? std::max(depth_hi, exit) : 1.0f;
        if (entry <= exit || !(entry == entry && exit == exit)) {
          covered_lo = glm::min(covered_lo, glm::ivec2(x, y));
          covered_hi = glm::max(covered_hi, glm::ivec2(x, y));
        }
      }
  FrameBounds b;
  if (covered_hi.x < 0) {
    b.lo = glm::vec3(1.0f);
    b.hi = glm::vec3(0.0f);
    return b;
  }
  // Texel x's centre lies at (x - gutter + 0.5) / tile_resolution across the tile.
  const float texel = 1.0f / float(tiles.tile_resolution);
  const glm::vec2 uv_lo = (glm::vec2(covered_lo - tiles.gutter) + 0.5f - 1.5f) * texel;
  const glm::vec2 uv_hi = (glm::vec2(covered_hi - tiles.gutter) + 0.5f + 1.5f) * texel;
  b.lo = glm::clamp(glm::vec3(uv_lo, depth_lo), 0.0f, 1.0f);
  b.hi = glm::clamp(glm::vec3(uv_hi, depth_hi), 0.0f, 1.0f);
  return b;
}

}  // namespace

std::vector<FrameBounds> planarFrameBounds(const PlanarLayers& atlas, const TileGrid& tiles, int frame_count) {
  std::vector<FrameBounds> out;
  if (atlas.resolution <= 0 || tiles.pitch() <= 0 || tiles.tile_resolution <= 0 || tiles.columns <= 0 ||
      atlas.layer_count < 2 || atlas.depth.size() < atlas.texelCount() * size_t(atlas.layer_count))
    return out;
  for (int f = 0; f < frame_count; ++f) {
    const FrameBounds layer = tileBounds(atlas, tiles, (f % tiles.columns) * tiles.pitch(), (f / tiles.columns) * tiles.pitch());
    out.push_back({fromLayerSpace(layer.lo, atlas.axis), fromLayerSpace(layer.hi, atlas.axis)});
  }
  return out;
}

void deriveFrameBounds(Pack& pack) {
  if (!pack.manifest.animation) return;
  Animation& a = *pack.manifest.animation;
  a.planar_frame_bounds = planarFrameBounds(pack.planar_atlas, a.planar_tiles, a.frame_count);
}

}  // namespace boxcast
