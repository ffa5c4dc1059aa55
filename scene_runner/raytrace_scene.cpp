#include "scene_runner/raytrace_scene.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "core/thread_pool.h"
#include "raytrace/ray_tracer.h"
#include "runtime/image_files.h"
#include "scene_runner/pack_meshes.h"
#include "scene_runner/scene_instances.h"

namespace boxcast {
namespace {

TracedEffects tracedEffects(const std::vector<std::string>& effects) {
  TracedEffects e;
  e.self_shadowing = hasEffect(effects, "self-shadowing");
  e.shadows = hasEffect(effects, "shadows");
  e.reflection = hasEffect(effects, "reflection");
  e.refraction = hasEffect(effects, "refraction");
  e.absorption = hasEffect(effects, "absorption");
  return e;
}

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void checkRaytraceRunFlags(const SceneRunOptions& o) {
  checkSceneRunFlags(o);
  const std::pair<const char*, bool> unused[] = {{"--window", o.window},
                                                 {"--frames", o.frames != 1},
                                                 {"--count-fragments", o.count_fragments},
                                                 {"--no-depth-output", !o.write_depth},
                                                 {"--frag-depth", o.frag_depth},
                                                 {"--occlusion-batches", o.occlusion_batches != 0}};
  for (const auto& [flag, given] : unused)
    if (given) throw InputError(flag, "not with --mode raytrace (it traces one frame, headless, on the CPU)");
}

void addSceneObjects(const Scene& scene, const std::vector<Pack>& packs, TracedScene& traced) {
  for (const SceneMesh& m : scene.meshes) {
    // The frame an animated mesh shows at time 0 (runScene's rule).
    std::vector<TriangleMesh> frames = sceneMeshFrames(m);
    const int fps = m.animation ? m.animation->frames_per_second : 1;
    const size_t frame = size_t(animationFrameAt(0.0, 0.0f, int(frames.size()), fps));
    // A scene mesh is drawn in its one albedo whatever colours its file holds (white corners, times
    // the object's tint), unless it asks for its own colours, as the rasteriser draws it.
    TriangleMesh& shown = frames[frame];
    if (!m.source_colours) paintWhite(shown);
    const uint32_t mesh = traced.addMesh(std::move(shown));
    traced.addObject({mesh, m.model, m.albedo, m.material});
  }
  if (!scene.instance_sets.empty()) {
    // An animated pack's instances show their pose at time 0, as --mode mesh draws it
    // (appendPackMeshDraws): a frame's mesh is added once, when an instance first shows it; a rig
    // pack's instances are each posed.
    std::vector<PackSource> sources;
    std::vector<std::vector<int64_t>> frame_mesh(packs.size());
    for (size_t i = 0; i < packs.size(); ++i) {
      sources.push_back(loadPackSource(packs[i]));
      frame_mesh[i].assign(sources[i].frames.size(), -1);
    }
    SceneInstances instances(scene, packs);
    const std::vector<shader::InstanceData>& all = instances.at(0.0);
    for (size_t k = 0; k < all.size(); ++k) {
      const shader::InstanceData& instance = all[k];
      const size_t pack = size_t(instance.scale_pack.w);
      const InstancePlayback playback = playbackOf(instance, instances.playbacks(), k);
      const double shown_s = instances.shownTime();
      int64_t mesh = -1;
      if (sources[pack].rig) {
        mesh = traced.addMesh(instanceMesh(sources[pack], playback, shown_s));
      } else {
        const size_t frame = instanceFrame(sources[pack], playback, shown_s);
        if (frame_mesh[pack][frame] < 0) frame_mesh[pack][frame] = traced.addMesh(TriangleMesh(sources[pack].frames[frame]));
        mesh = frame_mesh[pack][frame];
      }
      traced.addObject({uint32_t(mesh), instanceModel(instance), scene.packs[pack].albedo, scene.packs[pack].material});
    }
  }
  traced.commit();
}

int raytraceScene(const Scene& scene, const SceneRunOptions& o, std::vector<Pack> packs) {
  checkRaytraceRunFlags(o);
  const auto start = std::chrono::steady_clock::now();
  if (packs.empty() && !scene.instance_sets.empty())
    for (const ScenePack& p : scene.packs) packs.push_back(readPack(p.path));
  const std::unique_ptr<Environment> environment = makeEnvironment(scene.environment);
  TracedScene traced;
  addSceneObjects(scene, packs, traced);
  const double build_ms = millisecondsSince(start);

  TraceSettings settings;
  settings.light = scene.light;
  settings.background = scene.background;
  settings.effects = tracedEffects(scene.effects);
  const auto trace_start = std::chrono::steady_clock::now();
  const TracedImage image = traceImage(traced, *environment, settings, cameraAt(scene, 0.0), uint32_t(scene.width),
                                       uint32_t(scene.height));
  const double trace_ms = millisecondsSince(trace_start);
  if (!o.out.empty()) writeColorImage(framePath(o.out, 0), ColorImage{image.width, image.height, image.rgba});
  if (!o.depth_out.empty()) writeDepthImage(o.depth_out, image.width, image.height, image.view_depth);

  const unsigned threads = ThreadPool::resolveThreads(settings.threads);
  const std::string device = "CPU ray tracer (Embree), " + std::to_string(threads) + " threads";
  if (o.stats || !o.stats_json.empty()) {
    size_t covered = 0;
    for (float d : image.view_depth) covered += std::isfinite(d);
    nlohmann::json s;
    s["device"] = device;
    s["width"] = scene.width;
    s["height"] = scene.height;
    s["frames"] = 1;
    s["mode"] = "raytrace";
    s["effects"] = scene.effects;
    s["objects"] = traced.objectCount();
    s["build_ms"] = build_ms;
    s["trace_ms"] = trace_ms;
    s["covered_pixels"] = covered;
    if (o.stats) std::printf("%s\n", s.dump(2).c_str());
    if (!o.stats_json.empty()) {
      std::ofstream out(o.stats_json);
      out << s.dump(2) << "\n";
      if (!out) throw InputError(o.stats_json, "cannot write");
    }
  } else {
    std::printf("raytraced %dx%d on the %s: %.0f ms (scene build %.0f ms), %zu objects\n", scene.width, scene.height,
                device.c_str(), trace_ms, build_ms, traced.objectCount());
  }
  return 0;
}

}  // namespace boxcast
