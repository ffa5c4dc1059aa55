// Levels of detail for the polygon peers of the benches (runtime/instanced_meshes.h): the full mesh
// and meshoptimizer simplifications of it (Debian libmeshoptimizer-dev). The runtime never
// simplifies; a user drawing a polygon crowd would, so the peer gets LODs.
#pragma once

#include <span>
#include <vector>

#include "runtime/instanced_meshes.h"

namespace boxcast::cli {

// lods[0] is `full`; then one meshopt_simplify of it per ratio (share of its triangles, in
// decreasing order), with no error limit, its corner normals recomputed. error_model is
// meshoptimizer's relative error times meshopt_simplifyScale, i.e. model units, made
// non-decreasing over the LODs (InstancedMeshes picks the coarsest whose error projects small
// enough). `full` must be welded (shared vertices) for the simplifier to join anything.
std::vector<MeshLod> simplifiedLods(const TriangleMesh& full, std::span<const float> ratios);

}  // namespace boxcast::cli
