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
  // Two gaits each (the flock picks one by speed, demo_scenes/flock.h): a fish cruises or darts,
  // a bird flaps or glides on spread wings.
  if (species == Species::kBird)
    settings.deform_clips = {{"flap", Deformation::kFlap, kCreatureFrames}, {"glide", Deformation::kRest, 1}};
  else
    settings.deform_clips = {{"cruise", Deformation::kSwim, kCreatureFrames}, {"dart", Deformation::kDart, kCreatureFrames}};
  settings.frames_per_second = kCreatureFps;
  return cachedDemoPack(speciesMesh(species), kProceduralPrefix + speciesName(species), dir, settings);
}

}  // namespace boxcast::cli
