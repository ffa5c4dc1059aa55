// The demos' packs: procedural meshes baked once into the build folder's demo_cache and reused
// while their mesh and bake settings are unchanged (cachedPackFromMesh keys on the mesh's hash).
#pragma once

#include <filesystem>
#include <string>

#include "baker/bake_pack.h"
#include "core/pack.h"
#include "core/triangle_mesh.h"

namespace boxcast::cli {

// The pack of `mesh` (recorded as `source`) in `dir`: read if it was baked from the same mesh and
// settings, else baked there (printing a line) and returned.
Pack cachedDemoPack(const TriangleMesh& mesh, const std::string& source, const std::filesystem::path& dir,
                    const BakeSettings& settings);

}  // namespace boxcast::cli
