// Mip levels of layer grids that keep depth layers meaningful under filtering.
//
// Averaging depths across a silhouette would invent surface half-way to the empty value, so a
// parent texel's pair k is built from its 2x2 children like this:
//   - some child covers pair k (entry <= exit): entry = min of the covered entries, exit = max of
//     the covered exits (the parent's interval bounds everything its children hold: a conservative
//     hull, as in min/max depth mips for ray marching, e.g. Tevs et al., "Maximum Mipmaps for Fast,
//     Accurate, and Scalable Dynamic Height Field Rendering");
//   - no child covers it: the average of the children's inverted values, which stays inverted
//     (every child has entry > exit, so the means do too) and keeps the mirror that closes a
//     silhouette half-way under bilinear filtering.
// Normals average the children's non-zero normals of that layer (renormalised); albedo averages
// the covered children of the pair (all children if none is covered).
#pragma once

#include "core/planar_layers.h"

namespace boxcast {

// The parent level of `child` (resolution must be even and >= 2).
PlanarLayers downsampleLayers(const PlanarLayers& child);

// Fills grid.mips with levels 1..: halving while the resolution is even and above 1, and at most
// `max_levels` levels in all (level 0 included; 0 = no limit). Animation atlases pass a limit so
// that every level keeps at least one gutter texel between tiles.
void buildLayerMips(PlanarLayers& grid, int max_levels = 0);

// How many levels buildLayerMips makes for this resolution and limit.
int mipLevelCount(int resolution, int max_levels = 0);

}  // namespace boxcast
