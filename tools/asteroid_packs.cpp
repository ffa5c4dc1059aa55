#include "asteroid_packs.h"

#include <cstdio>
#include <string>

#include "baker/bake_pack.h"
#include "cli_common.h"
#include "demo_cache.h"
#include "demo_scenes/procedural_meshes.h"

namespace boxcast::cli {

TriangleMesh asteroidMesh(int kind) { return *proceduralMesh(asteroidSource(kind)); }

std::string asteroidSource(int kind) { return kProceduralPrefix + std::string("asteroid:") + std::to_string(kind); }

std::filesystem::path asteroidPackFolder(int kind) {
  return std::filesystem::path(buildFolder()) / "demo_cache" / ("asteroid_" + std::to_string(kind));
}

// Reused while it was baked from the same mesh and settings (cachedPackFromMesh).
Pack asteroidPack(int kind, const std::filesystem::path& dir) {
  BakeSettings settings;
  settings.planar.resolution = 128;
  settings.bake_cube = false;
  return cachedDemoPack(asteroidMesh(kind), asteroidSource(kind), dir, settings);
}

}  // namespace boxcast::cli
