// The glass-and-ice demo as a Scene (`demo crystals`): a cluster of procedural crystals of three
// materials (clear glass, blue ice, amethyst) under the procedural sky, drawn with reflection,
// refraction and absorption together. Built here and run like any scene file.
#pragma once

#include <vector>

#include "core/pack.h"
#include "scene/scene.h"

namespace boxcast::cli {

inline constexpr int kCrystalKinds = 3;

// The scene at width x height, its packs baked or read from the cache into `packs`.
Scene crystalScene(int width, int height, std::vector<Pack>& packs);

}  // namespace boxcast::cli
