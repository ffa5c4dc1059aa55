// The whole bake of one mesh file into one pack folder.
#pragma once

#include <filesystem>

#include "baker/planar_bake.h"
#include "core/pack.h"

namespace boxcast {

// Loads `mesh_path`, bakes it and writes the pack at `pack_dir` (atomically). On any InputError
// nothing is written. Returns the pack as written.
Pack bakePackFromFile(const std::filesystem::path& mesh_path, const std::filesystem::path& pack_dir,
                      const PlanarBakeSettings& settings);

// Bakes an in-memory mesh (procedural asteroids, tests); `source_name` and the hash of the mesh's
// own arrays stand in for the source file.
Pack bakePackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                      const std::filesystem::path& pack_dir, const PlanarBakeSettings& settings);

}  // namespace boxcast
