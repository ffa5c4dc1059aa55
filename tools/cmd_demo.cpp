// boxcast demo asteroid-ring: asteroids baked on first run (cached in the build folder), orbiting
// a polygon planet; culled and sorted front to back on the CPU every frame. The scene is built
// here and run like any scene file (scene_runner.h).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "asteroid_packs.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "scene_runner.h"

namespace boxcast::cli {
namespace {

struct DemoOptions {
  std::string scene = "asteroid-ring";
  int instances = 10000;
  int width = 1024, height = 768;
  SceneRunOptions run;
  CLI::Option* frames_flag = nullptr;
};

int runDemo(const DemoOptions& o) {
  if (o.scene != "asteroid-ring")
    throw InputError("demo", "unknown scene '" + o.scene + "' (available: asteroid-ring)");
  if (o.instances < 1 || o.instances > 2000000) throw InputError("--instances", "expected 1..2000000");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError("--width/--height", "expected 16..8192");
  checkSceneRunFlags(o.run);

  const std::filesystem::path build = buildFolder();
  Scene scene;
  scene.width = o.width;
  scene.height = o.height;
  scene.camera.eye = {0.0f, 12.0f, 52.0f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.near_plane = 0.1f;
  scene.light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.3f, 0.4f));
  scene.background = {0.01f, 0.01f, 0.03f, 1.0f};  // space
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
  if (!run.window && !o.frames_flag->count()) run.frames = 10;
  if (run.window && !o.frames_flag->count()) run.frames = 0;  // until closed
  std::printf("asteroid ring: %d asteroids around a polygon planet, %dx%d\n", o.instances, o.width, o.height);
  const int status = runScene(scene, run, std::move(packs));
  if (!run.window) std::printf("image: %s\n", framePath(run.out, run.frames - 1).c_str());
  return status;
}

}  // namespace

Runner addDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "run a demo scene (default asteroid-ring)");
  cmd->add_option("scene", o->scene, "asteroid-ring");
  cmd->add_option("--instances", o->instances, "number of asteroids");
  addImageSizeFlags(cmd, o->width, o->height);
  o->frames_flag = addSceneRunFlags(
      cmd, o->run, "headless: image (default build/asteroid_ring.png; a %04d pattern keeps every frame)");
  return [o] { return runDemo(*o); };
}

}  // namespace boxcast::cli
