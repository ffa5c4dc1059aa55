// The flock demo's species: procedural meshes (demo_scenes/creatures.h), baked with their
// animation (fish: swim, birds: flap) on first run into the build folder's demo_cache and reused
// while the generator's output (by its hash) and the bake settings are unchanged, as the
// asteroids are (asteroid_packs.h). Shared by `demo flock` and `bench boids`.
#pragma once

#include <filesystem>
#include <string>

#include "core/pack.h"
#include "core/triangle_mesh.h"

namespace boxcast::cli {

enum class Species { kSlenderFish, kDeepFish, kBird };
inline constexpr Species kAllSpecies[] = {Species::kSlenderFish, Species::kDeepFish, Species::kBird};

// The animation every species is baked with: two clips (its slow and fast gaits), the moving ones
// kCreatureFrames frames at kCreatureFps, a loop of one second (the flock wraps its phases at it).
inline constexpr int kCreatureFrames = 8;
inline constexpr int kCreatureFps = 8;

std::string speciesName(Species species);  // "fish_slender", "fish_deep", "bird"
TriangleMesh speciesMesh(Species species);
// build/demo_cache/<name>
std::filesystem::path speciesPackFolder(Species species);
// The species' pack in `dir`: read if it was baked from the same mesh and settings, else baked
// there (printing a line) and returned.
Pack speciesPack(Species species, const std::filesystem::path& dir);

}  // namespace boxcast::cli
