#include "scene_runner/scene_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>

#include <nlohmann/json.hpp>

#include "animation.h"
#include "baker/deform.h"
#include "baker/mesh_loader.h"
#include "core/input_error.h"
#include "core/median.h"
#include "demo_scenes/procedural_meshes.h"
#include "raytrace/environment.h"
#include "runtime/image_files.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"
#include "runtime/window.h"
#include "scene_runner/pack_meshes.h"
#include "scene_runner/scene_instances.h"

namespace boxcast {

TriangleMesh sceneMesh(const std::string& source) {
  if (std::optional<TriangleMesh> made = proceduralMesh(source)) return std::move(*made);
  return loadMesh(source);
}

std::vector<TriangleMesh> sceneMeshFrames(const SceneMesh& m) {
  if (!m.animation) return {sceneMesh(m.source)};
  const SceneMeshAnimation& a = *m.animation;
  std::vector<TriangleMesh> frames;
  if (!a.deform_clips.empty()) {
    const TriangleMesh rest = sceneMesh(m.source);
    for (const auto& [name, count] : a.deform_clips)
      for (int k = 0; k < count; ++k) frames.push_back(deformFrame(rest, deformationFromName(name), k, count));
  } else if (!a.deform.empty()) {
    const TriangleMesh rest = sceneMesh(m.source);
    const Deformation deformation = deformationFromName(a.deform);
    for (int k = 0; k < a.frame_count; ++k) frames.push_back(deformFrame(rest, deformation, k, a.frame_count));
  } else {
    for (const std::string& file : a.frames) frames.push_back(sceneMesh(file));
  }
  if (frames.empty()) throw InputError(m.source, "an animated mesh without frames");
  return frames;
}

void checkEffectsRasterised(const std::vector<std::string>& effects, const std::string& source, bool mesh_mode) {
  if (!mesh_mode) return;  // the impostor pass draws every effect
  for (const std::string& effect : effects)
    // The shadow map serves meshes as it serves impostors.
    if (effect != "animation" && effect != "shadows")
      throw InputError(source, "effect '" + effect + "' is drawn by --mode impostor and raytrace, not by --mode mesh");
}

namespace {

// This process's resident memory (Linux /proc/self/statm), in MiB; 0 where it cannot be read.
double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0.0, pages_resident = 0.0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return pages_resident * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// Pixels something was drawn into (finite view depth), whatever the background colour.
size_t coveredPixels(const std::vector<float>& view_depth) {
  size_t n = 0;
  for (float d : view_depth) n += std::isfinite(d);
  return n;
}

}  // namespace

int animationFrameAt(double time_s, float phase_s, int frame_count, int frames_per_second) {
  // One looping clip over every frame, as a deformation or a sequence is baked.
  Animation animation;
  animation.frame_count = std::max(frame_count, 1);
  animation.clips.push_back({"", 0, animation.frame_count, double(std::max(frames_per_second, 1)), true});
  InstancePlayback playback;
  playback.play.time_offset_s = phase_s;
  return int(framePick(animation, playback, time_s).frame_a);
}

std::string framePath(const std::string& pattern, int frame) {
  if (pattern.find('%') == std::string::npos) return pattern;
  char buf[4096];
  std::snprintf(buf, sizeof(buf), pattern.c_str(), frame);
  return buf;
}

void checkSceneRunFlags(const SceneRunOptions& o) {
  if (o.window) {
    const std::pair<const char*, bool> headless_only[] = {{"--out", !o.out.empty()},
                                                           {"--depth-out", !o.depth_out.empty()},
                                                           {"--stats", o.stats},
                                                           {"--stats-json", !o.stats_json.empty()}};
    for (const auto& [flag, given] : headless_only)
      if (given) throw InputError(flag, "not with --window (a window shows its frame time in the title; save a frame with --screenshot)");
  } else if (!o.screenshot.empty()) {
    throw InputError("--screenshot", "only with --window (headless, use --out)");
  }
  if (o.occlusion_batches != 0 && !o.write_depth)
    throw InputError("--occlusion-batches", "not with --no-depth-output (the batches exist for the depth output)");
}

namespace {

// The flags and scene fields runScene refuses, checked before anything is read or opened.
void checkSceneRunInputs(const Scene& scene, const SceneRunOptions& o) {
  checkSceneRunFlags(o);
  checkEffectsRasterised(scene.effects, "effects", o.packs_as_meshes);
  const bool absorption = hasEffect(scene.effects, "absorption");
  const bool reflection = hasEffect(scene.effects, "reflection"), refraction = hasEffect(scene.effects, "refraction");
  // What the impostor effects see beyond the volume is the scene's environment (the procedural sky
  // by default); meshes reflect nothing. An environment image or faces that nothing would read (in
  // --mode mesh, or without reflection, refraction or absorption) is refused, not dropped.
  const bool environment_read = !o.packs_as_meshes && (absorption || reflection || refraction);
  if (!scene.environment.procedural() && !environment_read)
    throw InputError(scene.environment.image.empty() ? "environment.faces" : "environment.image",
                     o.packs_as_meshes ? "--mode mesh reflects nothing (the impostors' effects and --mode raytrace read it)"
                                       : "nothing reads it without reflection, refraction or absorption");
  if (o.occlusion_batches < 0 || o.occlusion_batches > 64)
    throw InputError("--occlusion-batches", "expected 0..64 (0 = default)");
  if (o.frames < 0 || (!o.window && o.frames < 1)) throw InputError("--frames", "expected a count >= 1");
  if (!(o.progress_seconds > 0.0 && o.progress_seconds <= 1e6))
    throw InputError("--progress-seconds", "expected a positive number of seconds");
  // snprintf gets the pattern, so it must hold exactly one %d and nothing else with a '%'.
  if (o.out.find('%') != std::string::npos &&
      !std::regex_match(o.out, std::regex("[^%]*%0?[0-9]*d[^%]*")))
    throw InputError("--out", "a frame pattern takes one %d (e.g. frame_%04d.png)");
}

// Per scene mesh, its frames, white unless the mesh keeps its source's colours.
std::vector<std::vector<TriangleMesh>> loadSceneMeshes(const Scene& scene) {
  std::vector<std::vector<TriangleMesh>> meshes;
  for (const SceneMesh& m : scene.meshes) {
    meshes.push_back(sceneMeshFrames(m));
    if (!m.source_colours)
      for (TriangleMesh& frame : meshes.back()) paintWhite(frame);
  }
  return meshes;
}

// The environment read (its file's errors name it) and resampled; none for the procedural sky.
std::optional<EnvironmentCube> loadEnvironmentCube(const Scene& scene) {
  if (scene.environment.procedural()) return std::nullopt;
  const std::unique_ptr<Environment> environment = makeEnvironment(scene.environment);
  return environmentCube([&](glm::vec3 d) { return environment->radiance(d); });
}

ImpostorVariant sceneVariant(const Scene& scene, const SceneRunOptions& o) {
  ImpostorVariant variant;
  variant.search = scene.search;
  variant.linear_steps = scene.linear_steps;
  variant.refine_steps = scene.refine_steps;
  variant.count_fragments = o.count_fragments;
  variant.write_depth = o.write_depth;
  variant.nearest_hit = !o.frag_depth;
  variant.occlusion_test = o.frag_depth && o.occlusion_batches > 1;
  variant.self_shadowing = hasEffect(scene.effects, "self-shadowing");
  if (variant.self_shadowing) {
    variant.shadow_samples = scene.light.shadow_samples;
    variant.light_radius = scene.light.angular_radius;
  }
  variant.shadows = hasEffect(scene.effects, "shadows");
  variant.absorption = hasEffect(scene.effects, "absorption");
  variant.reflection = hasEffect(scene.effects, "reflection");
  variant.refraction = hasEffect(scene.effects, "refraction");
  return variant;
}

// The packs on the GPU: as impostors, or (packs_as_meshes) each pack's source mesh into
// pack_meshes. Returns the packs' bounding radii, which the cull reads.
std::vector<float> addScenePacks(Renderer& renderer, const Scene& scene, const std::vector<Pack>& packs,
                                 bool packs_as_meshes, PackMeshes& pack_meshes) {
  std::vector<float> radii;
  for (size_t i = 0; i < packs.size(); ++i) {
    const ScenePack& p = scene.packs[i];
    if (!packs_as_meshes) {
      const uint32_t index =
          renderer.addPack(packs[i], p.albedo, representationFromName("representation", p.representation), p.path);
      renderer.setPackMaterial(index, p.material);
      continue;
    }
    PackSource source = loadPackSource(packs[i]);
    pack_meshes.frames.emplace_back();
    for (const TriangleMesh& m : source.frames) pack_meshes.frames.back().push_back(renderer.addMesh(m));
    // The frames of one source are alike in colour.
    pack_meshes.albedo.push_back(p.albedo * groundTruthTint(source.frames.at(0)));
    source.frames = {};  // on the GPU now; a rig's instances are posed from the rig itself
    pack_meshes.sources.push_back(std::move(source));
    radii.push_back(packBoundingRadius(packs[i]));
  }
  if (!packs_as_meshes) radii = renderer.packRadii();
  return radii;
}

// The scene's own meshes on the GPU, each drawn (its first frame) in `frame`. Returns per scene
// mesh its frames' renderer indices.
std::vector<std::vector<uint32_t>> addSceneMeshes(Renderer& renderer, const Scene& scene,
                                                  const std::vector<std::vector<TriangleMesh>>& meshes,
                                                  FrameInput& frame) {
  std::vector<std::vector<uint32_t>> mesh_frames(meshes.size());
  for (size_t i = 0; i < meshes.size(); ++i) {
    for (const TriangleMesh& m : meshes[i]) mesh_frames[i].push_back(renderer.addMesh(m));
    const glm::vec3 tint = scene.meshes[i].albedo * (meshes[i].empty() ? glm::vec3(1.0f) : groundTruthTint(meshes[i][0]));
    frame.meshes.push_back({mesh_frames[i][0], scene.meshes[i].model, tint});
  }
  return mesh_frames;
}

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// One step of the scene before a frame is drawn: the camera, the animated meshes' frames, the
// simulations, and the cull and sort of their instances. It keeps what the statistics report.
struct SceneStep {
  const Scene& scene;
  const SceneRunOptions& o;
  SceneInstances& instances;
  Renderer& renderer;
  Window* window;  // a window's camera belongs to the user, and a key triggers
  const std::vector<std::vector<uint32_t>>& mesh_frames;
  const std::vector<float>& radii;
  PackMeshes& pack_meshes;  // appendPackMeshDraws poses the rigs in it
  // The time animations are shown at: the scene's, or 0 when they are held still.
  bool playing = animationPlays(scene);
  bool triggered = false;
  // The renderer draws through the sorted indices: the CPU never gathers the instances.
  DrawOrder visible;
  VisibilityScratch scratch;
  size_t instances_total = 0;
  std::vector<double> visibility_ms, simulation_ms;  // CPU: cull + sort, simulations, per frame

  void operator()(double time_s, FrameInput& f) {
    const double shown_s = playing ? time_s : 0.0;
    if (!window) f.camera = cameraAt(scene, time_s);
    // The animated meshes show the frame the impostors' rule picks at this time (phase 0).
    for (size_t i = 0; i < mesh_frames.size(); ++i)
      if (const auto& a = scene.meshes[i].animation)
        f.meshes[i].mesh = mesh_frames[i][size_t(animationFrameAt(shown_s, 0.0f, int(mesh_frames[i].size()),
                                                                  a->frames_per_second))];
    if (window ? window->keyTapped('F') : (!triggered && o.trigger_at_s >= 0.0 && time_s >= o.trigger_at_s)) {
      triggered = true;
      instances.trigger(o.trigger_action);
    }
    const auto simulation_start = std::chrono::steady_clock::now();
    const std::vector<shader::InstanceData>& all = instances.at(time_s);
    simulation_ms.push_back(millisecondsSince(simulation_start));
    instances_total = all.size();
    const glm::mat4 view = f.camera.view();
    const glm::mat4 view_proj =
        f.camera.projection(float(renderer.width()) / float(renderer.height())) * view;
    const auto start = std::chrono::steady_clock::now();
    cullAndSortDrawOrder(all, radii, view, view_proj, visible, scratch);
    visible.instances_version = instances.version();
    visibility_ms.push_back(millisecondsSince(start));
    if (o.packs_as_meshes) {
      f.meshes.resize(mesh_frames.size());  // the scene's own meshes, then the instances'
      appendPackMeshDraws(visible, instances.playbacks(), instances.shownTime(), pack_meshes, renderer, f.meshes);
    } else {
      f.ordered = &visible;
    }
  }
};

// Per headless frame, the passes' GPU times (Renderer::lastPassTimes) and the CPU's preparation.
struct FrameTimes {
  std::vector<double> frame_ms, mesh_ms, impostor_ms, box_ms, tiled_ms, small_ms, shadow_ms, prepare_ms;
  // Memory over a long run: resident size once the first tenth of the frames has warmed every
  // cache and pool (statistics: rss_mb).
  int warm_frames = 1;
  double rss_after_warmup_mb = 0.0;

  void add(const PassTimes& t) {
    frame_ms.push_back(t.total_ms);
    mesh_ms.push_back(t.mesh_ms);
    impostor_ms.push_back(t.impostor_ms);
    box_ms.push_back(t.box_ms);
    tiled_ms.push_back(t.tiled_ms);
    prepare_ms.push_back(t.cpu_prepare_ms);
    small_ms.push_back(t.small_ms);
    shadow_ms.push_back(t.shadow_ms);
  }
};

// The headless frames after a warm-up, each image written where --out asks, with a progress line
// on stderr every progress_seconds.
FrameTimes renderHeadless(Renderer& renderer, FrameInput& frame, const SceneRunOptions& o, SceneStep& step) {
  step(0.0, frame);
  renderer.render(frame);  // warm-up: the first draw of a pipeline compiles it
  FrameTimes times;
  times.frame_ms.reserve(size_t(o.frames)), times.mesh_ms.reserve(size_t(o.frames)),
      times.impostor_ms.reserve(size_t(o.frames));
  step.visibility_ms.reserve(size_t(o.frames) + 1);
  times.warm_frames = std::max(1, o.frames / 10);
  const auto started = std::chrono::steady_clock::now();
  auto last_progress = started;
  for (int f = 0; f < o.frames; ++f) {
    step(f / o.frames_per_second, frame);  // sets the frame's time too
    renderer.render(frame);
    times.add(renderer.lastPassTimes());
    const bool every_frame = o.out.find('%') != std::string::npos;
    if (!o.out.empty() && (every_frame || f + 1 == o.frames))
      writeColorImage(framePath(o.out, f), renderer.readColor());
    if (f + 1 == times.warm_frames) times.rss_after_warmup_mb = residentMegabytes();
    const auto now = std::chrono::steady_clock::now();
    if (f + 1 < o.frames && std::chrono::duration<double>(now - last_progress).count() >= o.progress_seconds) {
      last_progress = now;
      const double elapsed = std::chrono::duration<double>(now - started).count();
      std::fprintf(stderr, "boxcast: frame %d of %d (%.0f %%), %.1f s, about %.0f s left\n", f + 1, o.frames,
                   100.0 * (f + 1) / o.frames, elapsed, elapsed / (f + 1) * (o.frames - f - 1));
    }
  }
  return times;
}

// What --stats prints and --stats-json writes.
nlohmann::json sceneStatsJson(const Scene& scene, const SceneRunOptions& o, const VulkanContext& ctx,
                              Renderer& renderer, bool shadows, FrameTimes& t, SceneStep& step) {
  nlohmann::json s;
  s["device"] = ctx.deviceName();
  s["width"] = scene.width;
  s["height"] = scene.height;
  s["frames"] = o.frames;
  s["frame_ms_median"] = median(t.frame_ms);
  // impostor_ms is the boxes' pass (impostor_box_ms), the tiled pass (impostor_tiled_ms) and the
  // small-instance pass with the nearest-hit resolve (impostor_small_ms), each a median of its own.
  s["passes"] = {{"mesh_ms", median(t.mesh_ms)},
                 {"impostor_ms", median(t.impostor_ms)},
                 {"impostor_box_ms", median(t.box_ms)},
                 {"impostor_tiled_ms", median(t.tiled_ms)},
                 {"impostor_small_ms", median(t.small_ms)}};
  if (shadows) {
    s["passes"]["shadow_ms"] = median(t.shadow_ms);
    s["shadow_casters"] = renderer.lastShadowCasters();
  }
  s["instances_total"] = step.instances_total;
  s["instances_drawn"] = step.visible.order.size();
  s["small_instances"] = renderer.lastSmallInstances();  // ray-cast by the small-instance pass
  s["tiled_instances"] = renderer.lastTiledInstances();  // ray-cast by the tiled pass
  s["tile_entries"] = renderer.lastTileEntries();
  s["cpu_visibility_ms"] = median(step.visibility_ms);
  s["cpu_prepare_ms"] = median(t.prepare_ms);  // the renderer's CPU part: split, tile bins, uploads
  s["cpu_simulation_ms"] = median(step.simulation_ms);
  s["covered_pixels"] = coveredPixels(renderer.readViewDepth());
  if (o.count_fragments) s["shaded_fragments"] = renderer.lastShadedFragments();
  s["search"] = searchMethodName(scene.search);
  s["linear_steps"] = scene.linear_steps;
  s["refine_steps"] = scene.refine_steps;
  s["depth_output"] = !o.write_depth               ? "box_faces"
                      : renderer.nearestHitLastFrame() ? "nearest_hit"
                                                       : "frag_depth";
  s["occlusion_batches"] = renderer.impostorBatches();
  s["rss_mb"] = {{"after_warmup", t.rss_after_warmup_mb}, {"end", residentMegabytes()}, {"warmup_frames", t.warm_frames}};
  return s;
}

// The headless run's figures: into `stats` when given, then as JSON (--stats, --stats-json) or one line.
void reportHeadless(const Scene& scene, const SceneRunOptions& o, const VulkanContext& ctx, Renderer& renderer,
                    bool shadows, FrameTimes& t, SceneStep& step, SceneRunStats* stats) {
  if (stats) {
    *stats = {ctx.deviceName(), o.frames, median(t.frame_ms), median(t.impostor_ms), median(t.mesh_ms),
              median(t.shadow_ms), median(step.simulation_ms), median(step.visibility_ms), step.instances_total,
              step.visible.order.size()};
  }
  if (o.stats || !o.stats_json.empty()) {
    const nlohmann::json s = sceneStatsJson(scene, o, ctx, renderer, shadows, t, step);
    if (o.stats) std::printf("%s\n", s.dump(2).c_str());
    if (!o.stats_json.empty()) {
      std::ofstream out(o.stats_json);
      out << s.dump(2) << "\n";
      if (!out) throw InputError(o.stats_json, "cannot write");
    }
  } else {
    std::printf("rendered %d frame(s) %dx%d on %s: %.2f ms median (meshes %.2f, impostors %.2f), "
                "%zu of %zu instances drawn\n",
                o.frames, scene.width, scene.height, ctx.deviceName().c_str(), median(t.frame_ms),
                median(t.mesh_ms), median(t.impostor_ms), step.visible.order.size(), step.instances_total);
  }
}

}  // namespace

int runScene(const Scene& scene, const SceneRunOptions& o, std::vector<Pack> packs, SceneRunStats* stats) {
  checkSceneRunInputs(scene, o);
  if (packs.empty())
    for (const ScenePack& p : scene.packs) packs.push_back(readPack(p.path));
  std::vector<std::vector<TriangleMesh>> meshes = loadSceneMeshes(scene);  // per scene mesh, its frames
  SceneInstances instances(scene, packs);
  // The environment before any Vulkan work.
  const std::optional<EnvironmentCube> environment_cube = loadEnvironmentCube(scene);

  VulkanContext ctx(o.window ? Window::contextOptions() : ContextOptions{});
  std::unique_ptr<Window> window;
  if (o.window) window = std::make_unique<Window>(ctx, uint32_t(scene.width), uint32_t(scene.height), "boxcast");
  const ImpostorVariant variant = sceneVariant(scene, o);
  Renderer renderer(ctx, uint32_t(scene.width), uint32_t(scene.height), variant);
  renderer.setOcclusionBatches(o.occlusion_batches);
  if (environment_cube) renderer.setEnvironment(*environment_cube);
  PackMeshes pack_meshes;  // packs_as_meshes: each pack's source mesh in place of its impostors
  const std::vector<float> radii = addScenePacks(renderer, scene, packs, o.packs_as_meshes, pack_meshes);

  FrameInput frame;
  frame.light = scene.light;
  frame.clear_color = scene.background;
  const std::vector<std::vector<uint32_t>> mesh_frames = addSceneMeshes(renderer, scene, meshes, frame);
  meshes.clear();  // on the GPU now
  SceneStep step{scene, o, instances, renderer, window.get(), mesh_frames, radii, pack_meshes};
  frame.camera = cameraAt(scene, 0.0);
  if (window) {
    const int status = runViewerLoop(*window, renderer, frame, {o.frames, o.screenshot},
                                     [&](double time_s, FrameInput& f) { step(time_s, f); });
    return status != 0 ? status : validationStatus(ctx);
  }

  FrameTimes times = renderHeadless(renderer, frame, o, step);
  if (!o.depth_out.empty())
    writeDepthImage(o.depth_out, renderer.width(), renderer.height(), renderer.readViewDepth());
  reportHeadless(scene, o, ctx, renderer, variant.shadows, times, step, stats);
  return validationStatus(ctx);
}

}  // namespace boxcast
