// The flock's procedural creatures, each one closed lofted surface (rings of a cross-section swept
// along an axis, a pole at each end), so the baker's inside test holds without a winding number.
// Model axes as the flock orients them: +x the heading, +y up.
#pragma once

#include "core/triangle_mesh.h"

namespace boxcast {

// A fish about 1 unit long: a tapered body with pectoral fins and a tall tail fin. It is wider
// (fins) than tall, so the `swim` deformation (a wave along the middle axis, baker/deform.h)
// beats the tail sideways, as a fish does. kind 0 is slender, kind 1 deeper-bodied.
TriangleMesh makeFish(int kind);

// A bird with a 1-unit wingspan along z: the `flap` deformation beats the wing tips (the ends of
// the longest axis) up and down along y, the shortest.
TriangleMesh makeBird();

}  // namespace boxcast
