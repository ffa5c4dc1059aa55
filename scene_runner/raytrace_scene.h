// Runs a Scene through the CPU ray tracer (raytrace/ray_tracer.h) instead of the GPU: what
// `render --mode raytrace` does. Every polygon mesh of the scene and every instance's pack, as the
// pack's source mesh with the instance's transform, at time 0, seen by the scene's camera, with
// the scene's effects, materials and environment. Writes the same files as runScene.
#pragma once

#include <vector>

#include "core/pack.h"
#include "raytrace/traced_scene.h"
#include "scene/scene.h"
#include "scene_runner/scene_runner.h"

namespace boxcast {

// The options runScene takes that the ray tracer has no use for (a window, several frames, the
// impostor pass's switches) are refused naming the flag, as checkSceneRunFlags refuses others.
void checkRaytraceRunFlags(const SceneRunOptions& options);

// The scene's meshes and instances as traced objects (committed). `packs`: as runScene's.
void addSceneObjects(const Scene& scene, const std::vector<Pack>& packs, TracedScene& traced);

// Returns the exit status (0). Statistics (--stats, --stats-json) give the trace's wall time.
int raytraceScene(const Scene& scene, const SceneRunOptions& options, std::vector<Pack> packs = {});

}  // namespace boxcast
