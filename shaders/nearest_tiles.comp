#version 460
// The farthest hit so far in each 8 x 8 tile of the nearest-hit buffer, after the box and tiled
// passes (runtime/nearest_hit.h, recordTileDepth): the small-instance pass skips an instance whose
// box lies behind it in every tile the box covers, without walking its pixels.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "bindings.h"

// One invocation per tile (a barrier per tile to share the work costs lavapipe more).
layout(local_size_x = 8, local_size_y = 8) in;
// Per pixel its word, then per tile (row-major) the tile's farthest depth bits in the high half.
layout(std430, set = 0, binding = BC_NEAREST_BUFFER) buffer NearestBlock { uint64_t nearest[]; };
layout(push_constant) uniform Size { uvec2 size; };

void main() {
  uvec2 tiles = (size + 7u) / 8u;
  uvec2 tile = gl_GlobalInvocationID.xy;
  if (tile.x >= tiles.x || tile.y >= tiles.y) return;
  uvec2 last = min(tile * 8u + 7u, size - 1u);
  // Reversed-Z depths are >= 0, so their bits order as the depths do.
  uint farthest = 0xffffffffu;
  for (uint y = tile.y * 8u; y <= last.y; ++y)
    for (uint x = tile.x * 8u; x <= last.x; ++x) farthest = min(farthest, uint(nearest[y * size.x + x] >> 32));
  nearest[size.x * size.y + tile.y * tiles.x + tile.x] = uint64_t(farthest) << 32;
}
