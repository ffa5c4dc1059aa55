// Welding coincident vertices: exporters split a vertex once per (position, normal, uv) it carries,
// and UV spheres write one pole vertex per segment, so a mesh that is closed as a surface arrives
// with its seams and poles as open edges. The topology check (boundaryEdgeCount) then calls it
// open, and the bake pays for the generalized winding number and the caps of an open mesh on a
// mesh without a single hole. Welding first gives such a mesh back its closed topology.
#pragma once

#include <cstddef>

#include "core/triangle_mesh.h"

namespace boxcast {

// Two positions are one vertex when they lie within this fraction of the mesh's bounding-box
// diagonal on every axis. Bit-identical copies (what exporters write: the same float printed the
// same way reads back the same) are the common case; the tolerance also catches copies computed
// twice (a seam at phi = 2 pi instead of 0 lands a few float ulps away, about 1e-7 of the size)
// and is still far below any edge a bake can resolve (a 4096-texel grid's texel is 2.4e-4 of the
// size) and below a half-float depth step (about 5e-4 of the box), so it never merges two
// vertices the bake could tell apart.
inline constexpr float kWeldTolerance = 1e-6f;

struct WeldResult {
  size_t positions_merged = 0;     // positions removed: each was within tolerance of one kept
  size_t triangles_dropped = 0;    // triangles that had two corners on one welded vertex
};

// Merges positions within kWeldTolerance of the bounding-box diagonal (each joins the first
// position, in index order, within the tolerance of it: no chains) and renumbers `triangles`.
// `positions` keeps the first of each group, in the original order; the others are removed.
//
// Per-corner data (corner_normals, corner_colors, corner_uvs) is indexed by triangle corner, not by
// vertex, so it is left as it is: a crease or a UV seam keeps its split normals and coordinates.
// A triangle whose corners weld onto fewer than three vertices had (almost) no area before welding
// (a UV sphere's pole row written as a ring of coincident vertices gives such triangles); it would
// leave an edge used once, the topology check would still call the mesh open, so it is dropped,
// and its entries with it from every per-corner array (3 a triangle) and triangle_materials (1 a
// triangle) that is not empty, in step. `materials` is unchanged.
//
// Preconditions: finite positions, triangle indices within positions (loadMesh's checks). Per-corner
// arrays are empty or 3 per triangle. Runs in O(n) expected time (a hash of tolerance-sized cells).
WeldResult weldCoincidentPositions(TriangleMesh& mesh);

}  // namespace boxcast
