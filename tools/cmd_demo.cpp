// boxcast demo asteroid-ring: asteroids baked on first run (cached in the build folder), orbiting
// a polygon planet; culled and sorted front to back on the CPU every frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "baker/bake_pack.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "demo_scenes/asteroid.h"
#include "demo_scenes/asteroid_ring.h"
#include "demo_scenes/shapes.h"
#include "runtime/image_files.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"
#include "runtime/window.h"

namespace boxcast::cli {
namespace {

struct DemoOptions {
  std::string scene = "asteroid-ring";
  bool window = false;
  int instances = 10000;
  int frames = 10;
  int width = 1024, height = 768;
  std::string out;
  std::string screenshot;
};

constexpr int kAsteroidKinds = 3;

// A cached pack is reused only if it loads and was baked with today's settings.
Pack asteroidPack(int kind, const std::filesystem::path& cache) {
  PlanarBakeSettings settings;
  settings.resolution = 128;
  const std::filesystem::path dir = cache / ("asteroid_" + std::to_string(kind));
  try {
    Pack cached = readPack(dir);
    const std::string canonical = settings.canonical();
    if (cached.manifest.source_mesh == "procedural:asteroid:" + std::to_string(kind) &&
        cached.manifest.settings_hash == fnv1a64Hex(canonical.data(), canonical.size()))
      return cached;
  } catch (const InputError&) {
    // not baked yet, or from an older format: bake it again
  }
  std::printf("baking asteroid %d into %s\n", kind, dir.string().c_str());
  return bakePackFromMesh(makeAsteroid(uint32_t(kind + 1), 4),
                          "procedural:asteroid:" + std::to_string(kind), dir, settings);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int runDemo(const DemoOptions& o) {
  if (o.scene != "asteroid-ring")
    throw InputError("demo", "unknown scene '" + o.scene + "' (available: asteroid-ring)");
  if (o.instances < 1 || o.instances > 2000000) throw InputError("--instances", "expected 1..2000000");
  if (o.frames < 0) throw InputError("--frames", "expected a count >= 0");

  const std::filesystem::path cache = std::filesystem::path(buildFolder()) / "demo_cache";
  std::vector<Pack> packs;
  for (int k = 0; k < kAsteroidKinds; ++k) packs.push_back(asteroidPack(k, cache));

  AsteroidRingSettings ring_settings;
  ring_settings.count = uint32_t(o.instances);
  ring_settings.pack_count = kAsteroidKinds;
  AsteroidRing ring(ring_settings);

  VulkanContext ctx(o.window ? Window::contextOptions() : ContextOptions{});
  std::unique_ptr<Window> window;
  if (o.window)
    window = std::make_unique<Window>(ctx, uint32_t(o.width), uint32_t(o.height), "boxcast");
  Renderer renderer(ctx, uint32_t(o.width), uint32_t(o.height));
  const glm::vec3 rock_colors[kAsteroidKinds] = {{0.55f, 0.5f, 0.45f}, {0.6f, 0.58f, 0.55f}, {0.5f, 0.45f, 0.4f}};
  for (int k = 0; k < kAsteroidKinds; ++k) renderer.addPack(packs[k], rock_colors[k]);
  const std::vector<float> radii = renderer.packRadii();

  FrameInput frame;
  frame.camera.eye = {0.0f, 12.0f, 52.0f};
  frame.camera.target = {0.0f, 0.0f, 0.0f};
  frame.camera.near_plane = 0.1f;
  frame.clear_color = {0.01f, 0.01f, 0.03f, 1.0f};  // space
  frame.light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.3f, 0.4f));
  frame.meshes.push_back({renderer.addMesh(makeSphere(ring_settings.planet_radius, 128)),
                          glm::mat4(1.0f), glm::vec3(0.25f, 0.4f, 0.7f)});
  VisibleSet visible;
  VisibilityScratch scratch;
  double sort_ms = 0.0;
  auto simulate = [&](double time_s, FrameInput& f) {
    ring.update(time_s);
    const auto start = std::chrono::steady_clock::now();
    const glm::mat4 view = f.camera.view();
    const glm::mat4 view_proj = f.camera.projection(float(o.width) / float(o.height)) * view;
    cullAndSortFrontToBack(ring.instances(), radii, view, view_proj, visible, scratch);
    sort_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    f.impostors = &visible;
  };

  if (window) return runViewerLoop(*window, renderer, frame, {o.frames, o.screenshot}, simulate);

  std::vector<double> wall_ms, gpu_ms, cull_ms;
  simulate(0.0, frame);
  renderer.render(frame);  // warm-up: the first draw compiles the pipelines
  for (int f = 0; f < o.frames; ++f) {
    const auto start = std::chrono::steady_clock::now();
    simulate(f / 30.0, frame);
    renderer.render(frame);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    gpu_ms.push_back(renderer.lastPassTimes().total_ms);
    cull_ms.push_back(sort_ms);
  }
  const std::string out = o.out.empty() ? (std::filesystem::path(buildFolder()) / "asteroid_ring.png").string() : o.out;
  writeColorImage(out, renderer.readColor());
  std::printf("asteroid ring: %d asteroids (%zu drawn after culling), %dx%d on %s\n", o.instances,
              visible.instances.size(), o.width, o.height, ctx.deviceName().c_str());
  std::printf("frame time (median of %d): %.1f ms wall, %.1f ms GPU, %.2f ms cull+sort\n", o.frames,
              median(wall_ms), median(gpu_ms), median(cull_ms));
  std::printf("image: %s\n", out.c_str());
  return 0;
}

}  // namespace

Runner addDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "run a demo scene (default asteroid-ring)");
  cmd->add_option("scene", o->scene, "asteroid-ring");
  cmd->add_flag("--window", o->window, "open a window instead of rendering headless");
  cmd->add_option("--instances", o->instances, "number of asteroids");
  cmd->add_option("--frames", o->frames, "frames to run (window: 0 = until closed)");
  cmd->add_option("--width", o->width, "image width (px)");
  cmd->add_option("--height", o->height, "image height (px)");
  cmd->add_option("--out", o->out, "headless: image to write (default build/asteroid_ring.png)");
  cmd->add_option("--screenshot", o->screenshot, "window: save the last frame here");
  return [o] { return runDemo(*o); };
}

}  // namespace boxcast::cli
