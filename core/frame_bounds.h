// Where each frame of a planar animation atlas lies in the pack's box, so that a ray of an
// instance showing frames a and b searches only the part of the box that holds them
// (InstanceData::pose.w, shaders/shared/animation.h): an animated pack's box holds every frame,
// and one frame fills a fraction of it (a standing character in a box that holds its stride).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/pack.h"
#include "core/planar_layers.h"

namespace boxcast {

// Per frame of `atlas` (tiles laid as `tiles`), box coordinates ([0,1] per axis) outside which
// no filtered sample of that frame's tile is inside:
// - along the bake axis, from the least entry to the greatest exit of any pair of the tile's
//   texels, its gutter included: a filtered pair is a convex combination of four texels', so its
//   entry is at least their least entry and its exit at most their greatest exit, whatever they
//   hold (an empty pair is stored inverted, (1, 0) far from any surface, and narrows nothing);
// - across, the covered texels' centres, a texel and a half further each way: a mix of inverted
//   pairs is inverted, so a sample is inside only where one of its four texels is covered.
// A frame with nothing inside gets lo > hi. Empty for an atlas that is not there (resolution 0).
std::vector<FrameBounds> planarFrameBounds(const PlanarLayers& atlas, const TileGrid& tiles, int frame_count);

// Sets an animated pack's Animation::planar_frame_bounds from its planar atlas (readPack does; a
// pack baked in memory gets them here). A still pack is left as it is.
void deriveFrameBounds(Pack& pack);

}  // namespace boxcast
