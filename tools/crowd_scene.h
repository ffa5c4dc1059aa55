// The crowd demo as a Scene: Quake's "sydney" (Debian's assimp-testmodels, read at run time)
// walking a stone plaza, each character with its own clock, gait and fades between its run and
// stand clips (demo_scenes/crowd.h). Built here and run like any scene file.
#pragma once

#include <filesystem>
#include <vector>

#include "baker/bake_pack.h"
#include "core/pack.h"
#include "scene/scene.h"

namespace boxcast::cli {

struct CrowdSceneOptions {
  int characters = 10000;
  int width = 1024, height = 768;
  uint32_t seed = 1;
};

// The character: the assimp test model, where the package puts it (BOXCAST_ASSIMP_MODELS names
// another root). InputError naming the file when it is not there.
std::filesystem::path crowdCharacterSource();

// How the demo bakes it: clips run and stand, sized for a character a few dozen pixels tall.
BakeSettings crowdCharacterBake();

// Its pack, read from the build folder's demo cache when baked from these very bytes with
// crowdCharacterBake, else baked there (printing a line).
Pack crowdCharacterPack(const std::filesystem::path& dir);

// The scene, with its pack in `packs`.
Scene crowdScene(const CrowdSceneOptions& options, std::vector<Pack>& packs);

}  // namespace boxcast::cli
