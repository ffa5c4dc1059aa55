#include "asteroid_packs.h"

#include <cstdio>
#include <string>

#include "baker/bake_pack.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "demo_scenes/asteroid.h"

namespace boxcast::cli {

TriangleMesh asteroidMesh(int kind) { return makeAsteroid(uint32_t(kind + 1), 4); }

std::filesystem::path asteroidPackFolder(int kind) {
  return std::filesystem::path(buildFolder()) / "demo_cache" / ("asteroid_" + std::to_string(kind));
}

// A cached pack is reused only if it loads and was baked from the same mesh (the generator's
// output, by its hash: a change to the generator rebakes) and the same settings.
Pack asteroidPack(int kind, const std::filesystem::path& dir) {
  // What bakePackFromMesh bakes with, so that the canonical text compared is the one it records.
  BakeSettings settings;
  settings.planar.resolution = 128;
  settings.bake_cube = false;
  const std::string source = "procedural:asteroid:" + std::to_string(kind);
  const std::string canonical = settings.canonical();
  const TriangleMesh mesh = asteroidMesh(kind);
  try {
    Pack cached = readPack(dir);
    if (cached.manifest.source_mesh == source && cached.manifest.source_hash == meshHash(mesh) &&
        cached.manifest.settings_hash == fnv1a64Hex(canonical.data(), canonical.size()))
      return cached;
  } catch (const InputError&) {
    // not baked yet, or by an older build: bake it again
  }
  std::printf("baking asteroid %d into %s\n", kind, dir.string().c_str());
  return bakePackFromMesh(mesh, source, dir, settings);
}

}  // namespace boxcast::cli
