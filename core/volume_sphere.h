// A sphere around everything a pack's representation holds: every point the runtime's search can
// find inside (the layers as the shader samples them, filtered between texels). The tiled pass
// (runtime/tiled_instances.h) takes it as a tighter proxy than the box: a ray that misses it cannot
// hit, and no hit lies nearer than its near side.
#pragma once

#include <glm/glm.hpp>

#include "core/box.h"
#include "core/cube_layers.h"
#include "core/pack.h"
#include "core/planar_layers.h"

namespace boxcast {

struct VolumeSphere {
  glm::vec3 centre{0.0f};  // model units
  float radius = 0.0f;     // model units; 0: nothing inside
};

// The planar layers of a still pack in `box`: the pairs that hold an interval, at their texel
// centres, with two texels' slack across (bilinear filtering reaches the texels around a point,
// and an empty pair beside a covered one closes the interval half-way between them). With
// `tiles`, the layers are an animation's atlas: every frame's texels (their gutters too, at their
// tile's edge) at their place in their own tile, so the sphere holds every frame.
VolumeSphere planarVolumeSphere(const PlanarLayers& layers, const Box& box, const TileGrid* tiles = nullptr);

// A cube map: about its centre, out to the farthest exit of any pair (a filtered radius is a
// convex combination of the texels', and an empty pair never holds a point).
VolumeSphere cubeVolumeSphere(const CubeLayers& cube);

// The box's own: about its centre, to its corners.
VolumeSphere boxVolumeSphere(const Box& box);

}  // namespace boxcast
