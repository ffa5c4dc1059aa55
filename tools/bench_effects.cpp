// boxcast bench effects: what each impostor effect costs a frame (issue 12, point 3). The same
// scene is rendered with no effect, with each effect the impostor pass draws alone, and with all of
// them, side by side in one run: one asteroid filling the view, and the demo's asteroid ring. Each
// row is the median GPU frame time of --frames frames after runScene's warm-up frame (the first
// draw of a pipeline compiles it), and the impostor pass's part of it.
//
// `all` is every effect the impostor pass draws: self-shadowing, shadows, reflection, refraction
// and absorption. `shadows` adds the shadow map's pass (runtime/shadow_pass.h), timed apart; the
// one asteroid has nothing to shadow but itself, so there it is the map's cost alone. With refraction or absorption a pack is transparent (as the ray tracer takes it) and
// is not lit, so its shadow search never runs: `all` costs what glass that reflects, refracts and
// absorbs does.
#include <cstdio>
#include <memory>

#include "asteroid_packs.h"
#include "bench_commands.h"
#include "bench_output.h"
#include "core/input_error.h"
#include "runtime/vk_context.h"
#include "scene_flags.h"
#include "scene_runner/scene_runner.h"

namespace boxcast::cli {
namespace {

struct EffectsOptions {
  int ring_instances = 10000;
  int frames = 5;
  int width = 1024, height = 768;
  bool quick = false;
  std::string csv, plot;
  CLI::Option *ring_flag = nullptr, *frames_flag = nullptr, *width_flag = nullptr, *height_flag = nullptr;
};

struct EffectSet {
  const char* name;
  std::vector<std::string> effects;
};

const EffectSet kEffectSets[] = {
    {"none", {}},
    {"self-shadowing", {"self-shadowing"}},
    {"shadows", {"shadows"}},
    {"absorption", {"absorption"}},
    {"reflection", {"reflection"}},
    {"refraction", {"refraction"}},
    {"all", {"self-shadowing", "shadows", "reflection", "refraction", "absorption"}},
};

const glm::vec3 kRockColours[kAsteroidKinds] = {{0.8f, 0.72f, 0.64f}, {0.85f, 0.82f, 0.78f}, {0.72f, 0.64f, 0.56f}};

// An ice-like material: absorption has something to absorb, refraction ice's index, reflection
// the dielectric's Fresnel.
Material benchMaterial() {
  Material m;
  m.ior = 1.31f;
  m.absorption_colour = {0.55f, 0.8f, 0.95f};
  m.absorption_density = 0.6f;
  return m;
}

// One asteroid (kind 0) at the origin, seen from the side the render command's default eye takes,
// close enough to fill most of the image's height.
Scene objectScene(const EffectsOptions& o, const Pack& pack) {
  Scene scene;
  const Box& box = pack.manifest.box;
  scene.camera.target = box.centre();
  scene.camera.eye = box.centre() + glm::normalize(glm::vec3(1.0f, 0.7f, 1.3f)) * (1.1f * box.diagonal());
  scene.camera.near_plane = 0.002f * box.diagonal();
  scene.light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.3f, 0.4f));  // from the side: shadows show
  scene.width = o.width;
  scene.height = o.height;
  scene.packs.push_back({asteroidPackFolder(0).string(), kRockColours[0], "auto", benchMaterial()});
  SceneInstanceSet one;
  one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)});
  scene.instance_sets.push_back(one);
  return scene;
}

// The demo's asteroid ring (tools/cmd_demo.cpp): its camera, light, planet and three packs.
Scene ringScene(const EffectsOptions& o) {
  Scene scene;
  scene.width = o.width;
  scene.height = o.height;
  scene.camera.eye = {0.0f, 12.0f, 52.0f};
  scene.camera.near_plane = 0.1f;
  scene.light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.3f, 0.4f));
  scene.background = {0.01f, 0.01f, 0.03f, 1.0f};
  SceneMesh planet{"procedural:sphere", glm::mat4(1.0f), {0.25f, 0.4f, 0.7f}};
  planet.model[0][0] = planet.model[1][1] = planet.model[2][2] = 10.0f;
  scene.meshes.push_back(planet);
  SceneInstanceSet ring;
  ring.simulation = "asteroid-ring";
  ring.count = uint32_t(o.ring_instances);
  for (int k = 0; k < kAsteroidKinds; ++k) {
    scene.packs.push_back({asteroidPackFolder(k).string(), kRockColours[k], "auto", benchMaterial()});
    ring.packs.push_back(uint32_t(k));
  }
  scene.instance_sets.push_back(ring);
  return scene;
}

int runEffects(EffectsOptions o) {
  if (o.quick) {  // small defaults; flags given explicitly still win
    if (!o.ring_flag->count()) o.ring_instances = 2000;
    if (!o.frames_flag->count()) o.frames = 2;
    if (!o.width_flag->count()) o.width = 320;
    if (!o.height_flag->count()) o.height = 240;
  }
  if (o.ring_instances < 1 || o.ring_instances > 2000000) throw InputError("--instances", "expected 1..2000000");
  if (o.frames < 1 || o.frames > 1000) throw InputError("--frames", "expected 1..1000");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError("--width/--height", "expected 16..8192");
  checkOutputFolders({o.csv, o.plot});

  std::vector<Pack> packs;
  for (int k = 0; k < kAsteroidKinds; ++k) packs.push_back(asteroidPack(k, asteroidPackFolder(k)));
  std::string device;
  bool validation = false;
  {
    VulkanContext ctx(ContextOptions{});
    device = ctx.deviceName();
    validation = ctx.validationEnabled();
  }
  std::vector<Setting> settings = {
      {"resolution", std::to_string(o.width) + "x" + std::to_string(o.height)},
      {"object", "one asteroid (128^2 planar pack, kind 0) filling most of the view, lit from the side"},
      {"ring", "demo asteroid-ring: " + std::to_string(o.ring_instances) + " asteroids and the polygon planet"},
      {"material", "ior 1.31, absorption colour (0.55, 0.8, 0.95), density 0.6 per world unit, reflectance at normal incidence from the ior"},
      {"frames", std::to_string(o.frames) + " timed after one warm-up, median (GPU timestamps)"},
      {"march", std::string(searchMethodName(kDefaultSearch)) + " " + std::to_string(kDefaultLinearSteps) + "+" +
                    std::to_string(kDefaultRefineSteps)},
      {"all", "self-shadowing + shadows + reflection + refraction + absorption: a transparent pack is unlit, so no "
              "shadow search runs (the shadow map is still drawn)"},
  };
  printBenchHeader(stdout, "effects", device, settings);
  settings.insert(settings.begin(), Setting{"device", device});
  settings.insert(settings.begin(), Setting{"bench", "boxcast bench effects"});

  Progress progress("effects", 2.0 * double(std::size(kEffectSets)));
  Table table({"scene", "effects", "frame_ms", "impostor_ms", "shadow_map_ms", "vs_none", "drawn"});
  int status = 0;
  for (const char* which : {"object", "ring"}) {
    const Scene base = std::string(which) == "object" ? objectScene(o, packs[0]) : ringScene(o);
    double none_ms = 0.0;
    for (const EffectSet& set : kEffectSets) {
      Scene scene = base;
      scene.effects = set.effects;
      SceneRunOptions run;
      run.frames = o.frames;
      run.progress_seconds = 1e6;
      SceneRunStats stats;
      std::vector<Pack> scene_packs;
      for (size_t k = 0; k < scene.packs.size(); ++k) scene_packs.push_back(packs[k]);
      status = std::max(status, runScene(scene, run, std::move(scene_packs), &stats));
      if (set.effects.empty()) none_ms = stats.frame_ms_median;
      table.addRow({which, set.name, Cell(stats.frame_ms_median, 4), Cell(stats.impostor_ms_median, 4),
                    Cell(stats.shadow_ms_median, 4), Cell(stats.frame_ms_median / none_ms, 3),
                    uint64_t(stats.instances_drawn)});
      progress.step(std::string(which) + ", " + set.name + ": " + Cell(stats.frame_ms_median, 4).text() + " ms/frame", 1.0);
    }
  }

  printTableAndCsv(table, o.csv, settings);
  if (!o.plot.empty()) {
    std::vector<PlotPanel> panels;
    for (const char* which : {"object", "ring"}) {
      PlotPanel panel{std::string("ms per frame: ") + which, "effect set (0 none, 1 self-shadowing, 2 shadows, 3 absorption, 4 reflection, 5 refraction, 6 all)",
                      "ms per frame", false, false, {}, "top left"};
      PlotSeries series{"frame", {}, {}, 1, 1};
      for (size_t r = 0; r < table.rows().size(); ++r) {
        if (table.at(r, "scene").text() != which) continue;
        series.x.push_back(double(series.x.size()));
        series.y.push_back(table.at(r, "frame_ms").number());
      }
      panel.series.push_back(series);
      panels.push_back(panel);
    }
    writePlotAndPrint(o.plot, panels, {"boxcast bench effects: " + device, 560, 420, 2});
  }
  return std::max(status, finishBench(progress, validation, 0));
}

}  // namespace

Runner addBenchEffects(CLI::App& bench) {
  auto o = std::make_shared<EffectsOptions>();
  CLI::App* cmd = bench.add_subcommand("effects", "ms per frame with no effect, each impostor effect alone, and all");
  o->ring_flag = cmd->add_option("--instances", o->ring_instances, "asteroids in the ring (default 10000)");
  o->frames_flag = cmd->add_option("--frames", o->frames, "timed frames per row, median reported (default 5)");
  const auto size = addImageSizeFlags(cmd, o->width, o->height);
  o->width_flag = size.first;
  o->height_flag = size.second;
  cmd->add_flag("--quick", o->quick, "a small run for tests: 320x240, 2000 asteroids, 2 frames");
  cmd->add_option("--csv", o->csv, "write the table as CSV");
  cmd->add_option("--plot", o->plot, "write a PNG plot (gnuplot)");
  return [o] { return runEffects(*o); };
}

}  // namespace boxcast::cli
