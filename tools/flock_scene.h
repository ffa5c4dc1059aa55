// The flock demo as a Scene: a school of fish of two species and sizes steered around rocks in a
// box of water, with a flock of birds above it. Built here and run like any scene file
// (scene_runner/scene_runner.h); `bench boids` renders the same scene.
#pragma once

#include <vector>

#include "core/pack.h"
#include "scene/scene.h"

namespace boxcast::cli {

struct FlockSceneOptions {
  int boids = 10000;  // fish; the birds are a fiftieth of them (at least 100)
  int width = 1024, height = 768;
  uint32_t seed = 1;
  bool predator = false;  // released from the start
};

// The scene, with its packs baked or read from the cache into `packs` (scene.packs' order).
Scene flockScene(const FlockSceneOptions& options, std::vector<Pack>& packs);

}  // namespace boxcast::cli
