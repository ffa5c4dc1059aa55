// A procedural crystal for the glass-and-ice demo (`demo crystals`): a hexagonal prism with a
// pyramid at each end, like quartz, its ring radii, facet angles and length jittered by the seed so
// that a cluster is not one shape repeated. Flat facets are what make a crystal's reflections and
// refractions, so every face keeps its own normal.
#pragma once

#include <cstdint>

#include "core/triangle_mesh.h"

namespace boxcast {

// Axis along +y, about 2 units long and 0.7 wide, centred on the origin; closed and wound
// counter-clockwise seen from outside; the same mesh for the same seed.
TriangleMesh makeCrystal(uint32_t seed);

}  // namespace boxcast
