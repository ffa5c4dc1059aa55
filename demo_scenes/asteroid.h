// A procedural rocky asteroid: a displaced icosphere, for the asteroid-ring scene and as a bake
// input with a non-trivial, multi-layer surface.
#pragma once

#include <cstdint>

#include "core/triangle_mesh.h"

namespace boxcast {

// Icosahedron subdivided `subdivisions` times (clamped to 0..7; 20 * 4^s triangles, shared
// vertices), radius about 1, each vertex moved along its direction by seeded smooth noise and a
// few craters. The radial displacement stays within [-0.35, 0.35], so the surface is star-shaped
// about the origin: closed, never self-intersecting, counter-clockwise seen from outside. Same
// seed, same mesh (bit for bit on one build). corner_normals come from computeCornerNormals.
TriangleMesh makeAsteroid(uint32_t seed, int subdivisions);

}  // namespace boxcast
