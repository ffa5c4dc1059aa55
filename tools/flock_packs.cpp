#include "flock_packs.h"

#include <cstdio>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "cli_common.h"
#include "demo_cache.h"
#include "demo_scenes/procedural_meshes.h"

namespace boxcast::cli {

std::string speciesName(Species species) {
  switch (species) {
    case Species::kSlenderFish: return "fish_slender";
    case Species::kDeepFish: return "fish_deep";
    case Species::kBird: return "bird";
  }
  return "?";
}

TriangleMesh speciesMesh(Species species) { return *proceduralMesh(kProceduralPrefix + speciesName(species)); }

std::filesystem::path speciesPackFolder(Species species) {
  return std::filesystem::path(buildFolder()) / "demo_cache" / speciesName(species);
}

// Reused while it was baked from the same mesh and settings (cachedPackFromMesh).
Pack speciesPack(Species species, const std::filesystem::path& dir) {
  BakeSettings settings;
  settings.planar.resolution = 96;  // a fish is a few dozen pixels across in the demo
  settings.bake_cube = false;
  settings.deform = species == Species::kBird ? Deformation::kFlap : Deformation::kSwim;
  settings.frame_count = kCreatureFrames;
  settings.frames_per_second = kCreatureFps;
  return cachedDemoPack(speciesMesh(species), kProceduralPrefix + speciesName(species), dir, settings);
}

}  // namespace boxcast::cli
