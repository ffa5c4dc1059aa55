// boxcast demo asteroid-ring: asteroids baked on first run (cached in the build folder), orbiting
// a polygon planet; culled and sorted front to back on the CPU every frame.
// boxcast demo flock: a school of animated fish steered by boids around rocks, birds above
// (flock_scene.h). boxcast demo crowd: characters walking a plaza (crowd_scene.h). Each scene is
// built here and run like any scene file (scene_runner.h).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "asteroid_packs.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "crowd_scene.h"
#include "crystal_scene.h"
#include "flock_scene.h"
#include "scene_flags.h"

namespace boxcast::cli {
namespace {

struct DemoOptions {
  std::string scene = "asteroid-ring";
  // The paper's scene: its frame costs under half a second here (docs/results/).
  int instances = 250000;
  int boids = 10000;
  double predator_at = -1.0;
  uint32_t seed = 1;
  int width = 1024, height = 768;
  std::string effects;
  SceneRunOptions run;
  CLI::Option* effects_flag = nullptr;
  CLI::Option* frames_flag = nullptr;
  CLI::Option* instances_flag = nullptr;
  CLI::Option* boids_flag = nullptr;
  CLI::Option* predator_flag = nullptr;
};

void defaultFrames(const DemoOptions& o, SceneRunOptions& run) {
  if (!run.window && !o.frames_flag->count()) run.frames = 10;
  if (run.window && !o.frames_flag->count()) run.frames = 0;  // until closed
}

// Glass, ice and amethyst: the effects of light through a volume, together. --effects replaces
// the scene's own list (reflection, refraction, absorption).
int runCrystalDemo(const DemoOptions& o) {
  if (o.instances_flag->count()) throw InputError("--instances", "not for the crystals (a cluster of 21)");
  if (o.boids_flag->count()) throw InputError("--boids", "only for the flock");
  if (o.predator_flag->count()) throw InputError("--predator-at", "only for the flock");
  std::vector<Pack> packs;
  Scene scene = crystalScene(o.width, o.height, packs);
  if (o.effects_flag->count()) listEffects(scene, parseEffectList(o.effects, "--effects"));
  SceneRunOptions run = o.run;
  if (!run.window && run.out.empty()) run.out = (std::filesystem::path(buildFolder()) / "crystals.png").string();
  defaultFrames(o, run);
  // Nothing moves, and a frame of bent light takes seconds on lavapipe: two frames headless.
  if (!run.window && !o.frames_flag->count()) run.frames = 2;
  std::printf("crystals: %zu of glass, ice and amethyst, %dx%d\n", scene.instance_sets[0].instances.size(), o.width,
              o.height);
  const int status = runScene(scene, run, std::move(packs));
  if (!run.window) std::printf("image: %s\n", framePath(run.out, run.frames - 1).c_str());
  return status;
}

int runFlockDemo(const DemoOptions& o) {
  if (o.instances_flag->count()) throw InputError("--instances", "not for the flock (its count is --boids)");
  if (o.boids < 1 || o.boids > 4000000) throw InputError("--boids", "expected 1..4000000");
  if (o.predator_flag->count() && !(o.predator_at >= 0.0 && o.predator_at < 1e6))
    throw InputError("--predator-at", "expected a time in seconds >= 0");
  if (o.predator_flag->count() && o.run.window)
    throw InputError("--predator-at", "headless only (in the window, F releases the predator)");
  std::vector<Pack> packs;
  Scene scene = flockScene({o.boids, o.width, o.height, o.seed, false}, packs);
  if (o.effects_flag->count()) listEffects(scene, parseEffectList(o.effects, "--effects"));
  SceneRunOptions run = o.run;
  if (!run.window && run.out.empty()) run.out = (std::filesystem::path(buildFolder()) / "flock.png").string();
  defaultFrames(o, run);
  run.trigger_at_s = o.predator_at;
  run.trigger_action = "predator";
  std::printf("flock: %d fish and %u birds around three rocks, %dx%d%s\n", o.boids,
              scene.instance_sets[1].count, o.width, o.height,
              run.window ? " (drag: orbit, F: release or recall the predator)" : "");
  const int status = runScene(scene, run, std::move(packs));
  if (!run.window) std::printf("image: %s\n", framePath(run.out, run.frames - 1).c_str());
  return status;
}

// Characters walking a plaza, each with its own clips and fades (crowd_scene.h).
int runCrowdDemo(const DemoOptions& o) {
  if (o.boids_flag->count()) throw InputError("--boids", "only for the flock (the crowd's count is --instances)");
  if (o.predator_flag->count()) throw InputError("--predator-at", "only for the flock");
  const int characters = o.instances_flag->count() ? o.instances : 10000;
  if (characters < 1 || characters > 2000000) throw InputError("--instances", "expected 1..2000000");
  std::vector<Pack> packs;
  Scene scene = crowdScene({characters, o.width, o.height, o.seed}, packs);
  if (o.effects_flag->count()) listEffects(scene, parseEffectList(o.effects, "--effects"));
  SceneRunOptions run = o.run;
  if (!run.window && run.out.empty()) run.out = (std::filesystem::path(buildFolder()) / "crowd.png").string();
  defaultFrames(o, run);
  std::printf("crowd: %d characters (%s) walking a plaza, %dx%d\n", characters, crowdCharacterSource().string().c_str(),
              o.width, o.height);
  const int status = runScene(scene, run, std::move(packs));
  if (!run.window) std::printf("image: %s\n", framePath(run.out, run.frames - 1).c_str());
  return status;
}

int runDemo(const DemoOptions& o) {
  if (o.scene != "asteroid-ring" && o.scene != "flock" && o.scene != "crystals" && o.scene != "crowd")
    throw InputError("demo", "unknown scene '" + o.scene + "' (available: asteroid-ring, flock, crystals, crowd)");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError("--width/--height", "expected 16..8192");
  checkSceneRunFlags(o.run);
  // A bad effect list is named before any work (the impostor pass draws every effect).
  const std::vector<std::string> effects =
      o.effects_flag->count() ? parseEffectList(o.effects, "--effects") : std::vector<std::string>{};
  if (o.scene == "flock") return runFlockDemo(o);  // its scene is made in flock_scene.h
  if (o.scene == "crystals") return runCrystalDemo(o);  // crystal_scene.h
  if (o.scene == "crowd") return runCrowdDemo(o);        // crowd_scene.h
  if (o.boids_flag->count()) throw InputError("--boids", "only for the flock (the ring's count is --instances)");
  if (o.predator_flag->count()) throw InputError("--predator-at", "only for the flock");
  if (o.instances < 1 || o.instances > 2000000) throw InputError("--instances", "expected 1..2000000");
  const std::filesystem::path build = buildFolder();
  Scene scene;
  scene.width = o.width;
  scene.height = o.height;
  scene.camera.eye = {0.0f, 12.0f, 52.0f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.near_plane = 0.1f;
  scene.light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.3f, 0.4f));
  scene.background = {0.01f, 0.01f, 0.03f, 1.0f};  // space
  if (o.effects_flag->count()) listEffects(scene, effects);
  SceneMesh planet{"procedural:sphere", glm::mat4(1.0f), {0.25f, 0.4f, 0.7f}};
  planet.model[0][0] = planet.model[1][1] = planet.model[2][2] = 10.0f;  // AsteroidRingSettings' planet
  scene.meshes.push_back(planet);
  const glm::vec3 rock_colors[kAsteroidKinds] = {{0.8f, 0.72f, 0.64f}, {0.85f, 0.82f, 0.78f}, {0.72f, 0.64f, 0.56f}};
  std::vector<Pack> packs;
  SceneInstanceSet ring;
  ring.simulation = "asteroid-ring";
  ring.count = uint32_t(o.instances);
  for (int k = 0; k < kAsteroidKinds; ++k) {
    const std::filesystem::path dir = build / "demo_cache" / ("asteroid_" + std::to_string(k));
    packs.push_back(asteroidPack(k, dir));
    scene.packs.push_back({dir.string(), rock_colors[k]});
    ring.packs.push_back(uint32_t(k));
  }
  scene.instance_sets.push_back(ring);

  SceneRunOptions run = o.run;
  if (!run.window && run.out.empty()) run.out = (build / "asteroid_ring.png").string();
  defaultFrames(o, run);
  std::printf("asteroid ring: %d asteroids around a polygon planet, %dx%d\n", o.instances, o.width, o.height);
  const int status = runScene(scene, run, std::move(packs));
  if (!run.window) std::printf("image: %s\n", framePath(run.out, run.frames - 1).c_str());
  return status;
}

}  // namespace

Runner addDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "run a demo scene (default asteroid-ring)");
  cmd->add_option("scene", o->scene, "asteroid-ring, flock, crystals or crowd");
  o->instances_flag = cmd->add_option("--instances", o->instances,
                                      "asteroid-ring: number of asteroids (default 250000); crowd: characters (default 10000)");
  o->boids_flag = cmd->add_option("--boids", o->boids, "flock: number of fish (default 10000)");
  o->predator_flag = cmd->add_option("--predator-at", o->predator_at, "flock, headless: release the predator at this time (s)");
  cmd->add_option("--seed", o->seed, "flock: random seed");
  addImageSizeFlags(cmd, o->width, o->height);
  o->effects_flag = cmd->add_option("--effects", o->effects,
                                    "comma-separated effects: self-shadowing, shadows, reflection, refraction, "
                                    "absorption, animation (playback; on when --effects is not given)");
  o->frames_flag = addSceneRunFlags(
      cmd, o->run, "headless: image (default build/asteroid_ring.png, flock.png, crystals.png or crowd.png; a %04d pattern keeps every "
      "frame)");
  return [o] { return runDemo(*o); };
}

}  // namespace boxcast::cli
