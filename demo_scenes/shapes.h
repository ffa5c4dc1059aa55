// Procedural meshes with known analytic answers, for tests and scenes: their exact surfaces let
// tests compare a bake or a render against ground truth.
#pragma once

#include "core/triangle_mesh.h"

namespace boxcast {

// Unit-ish sphere of `radius` about the origin, `segments` around and segments/2 from pole to pole.
TriangleMesh makeSphere(float radius, int segments);

// Axis-aligned cube of edge `size` centred on the origin (12 triangles, flat corner normals).
TriangleMesh makeCube(float size);

// Torus about the z axis: ring radius `major`, tube radius `minor`.
TriangleMesh makeTorus(float major, float minor, int major_segments, int minor_segments);

}  // namespace boxcast
