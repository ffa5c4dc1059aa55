// The demo's asteroids: meshes made procedurally, baked once into the build folder's demo_cache
// and reused while their source and bake settings are unchanged. Shared by `demo asteroid-ring`
// and `bench instances`, so both draw the very same packs.
#pragma once

#include <filesystem>
#include <string>

#include "core/pack.h"
#include "core/triangle_mesh.h"

namespace boxcast::cli {

inline constexpr int kAsteroidKinds = 3;

// The source mesh of asteroid kind `kind` (0..kAsteroidKinds-1): 5,120 triangles, and the name its
// pack records for it ("procedural:asteroid:K", demo_scenes/procedural_meshes.h).
TriangleMesh asteroidMesh(int kind);
std::string asteroidSource(int kind);
// build/demo_cache/asteroid_<kind>
std::filesystem::path asteroidPackFolder(int kind);
// The pack of kind `kind` in `dir`: read if it was baked from the same mesh and settings, else
// baked there (printing a line) and returned.
Pack asteroidPack(int kind, const std::filesystem::path& dir);

}  // namespace boxcast::cli
