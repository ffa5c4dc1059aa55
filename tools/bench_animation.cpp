// boxcast bench animation: what an animated character costs as impostors, against a polygon
// crowd of the same characters.
//
// The character is the crowd demo's (tools/crowd_scene.h: Quake's sydney, clips run and stand).
// Per clip: its atlas frames, the bytes one frame holds on the GPU (the drawn representation's
// packGpuBytes shared over the atlas's frames; `inspect` shares planar and cube together out the
// same way), the bytes the peer's posed mesh of one frame holds (every LOD's vertex and index
// buffers), and the bake's time per frame (a fresh bake into a temporary folder with the demo's
// settings, its wall time over the atlas's frames; the phases are printed).
//
// Per character count: the crowd demo's scene run headless (runScene, median GPU frame), and its
// polygon peer in the same run: the same crowd (SceneInstances of the same scene), camera, light,
// resolution and ground slab, every character drawn as the instanced mesh of the atlas frame its
// playback shows (framePick's frame a), each frame posed from the rig at its atlas time and
// simplified by meshoptimizer, the coarsest LOD whose error projects to at most --lod-error
// pixels (runtime/instanced_meshes.h, as `bench instances` draws its mesh-lod peer). Both take one
// untimed frame at time 0 (the first draw compiles pipelines), then --frames timed ones at
// runScene's frame rate; the median of GPU timestamps around the passes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "baker/bake_pack.h"
#include "baker/rig_frames.h"
#include "bench_commands.h"
#include "bench_output.h"
#include "core/accuracy_bar.h"
#include "core/clip_playback.h"
#include "core/input_error.h"
#include "crowd_scene.h"
#include "mesh_lods.h"
#include "runtime/gpu_assets.h"
#include "runtime/image_files.h"
#include "runtime/instanced_meshes.h"
#include "runtime/visibility.h"
#include "scene_flags.h"
#include "scene_runner/pack_meshes.h"
#include "scene_runner/scene_instances.h"
#include "scene_runner/scene_runner.h"

namespace boxcast::cli {
namespace {

namespace fs = std::filesystem;

struct AnimationOptions {
  std::vector<int> counts = {10000, 100000, 250000};
  int width = 1024, height = 768;
  int frames = 5;
  double lod_error_px = 1.0;
  uint32_t seed = 1;
  bool quick = false;
  std::string csv, plot, images;
  CLI::Option *counts_flag = nullptr, *width_flag = nullptr, *height_flag = nullptr, *frames_flag = nullptr;
};

// The share of a posed frame's triangles each coarser LOD keeps (as `bench instances` simplifies).
const float kLodRatios[] = {0.5f, 0.1f, 0.02f};

struct BakeTiming {
  double seconds = 0.0;
  std::vector<std::pair<const char*, double>> phases;
};

// A fresh bake of the character with the demo's settings into a temporary folder, removed after.
BakeTiming timeFreshBake(const BakeSettings& settings) {
  const fs::path dir = fs::temp_directory_path() / ("boxcast_bench_animation_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  BakeProgress progress;
  const auto start = std::chrono::steady_clock::now();
  bakePackFromSource({crowdCharacterSource(), ""}, dir, settings, &progress);
  BakeTiming t;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.phases = progress.phase_seconds;
  std::error_code error;
  fs::remove_all(dir, error);
  return t;
}

// The peer's meshes: mesh f is the rig posed at atlas frame f (its clip's time k / fps, sampled as
// the bake samples it), then one more, the scene's ground slab.
struct PeerMeshes {
  std::vector<uint64_t> frame_bytes;  // per atlas frame, on the GPU
  std::vector<uint32_t> lod_triangles;  // frame 0's, per LOD
  uint32_t ground = 0;                  // the ground's mesh index
  std::vector<float> radii;             // per mesh, for culling
};

PeerMeshes addPeerMeshes(const Pack& pack, const Scene& scene, InstancedMeshes& meshes) {
  const PackSource source = loadPackSource(pack);
  if (!source.rig || !source.animation) throw InputError(pack.manifest.source_mesh, "not a rig's clips");
  const Rig& rig = *source.rig;
  const Animation& animation = *source.animation;
  PeerMeshes peer;
  const float radius = packBoundingRadius(pack);  // what runScene culls the impostors with
  for (const ClipEntry& clip : animation.clips)
    for (int k = 0; k < clip.frame_count; ++k) {
      const TriangleMesh posed =
          posedMesh(rig, sampleClipPose(rig, size_t(rig.findClip(clip.name)), k / clip.frames_per_second, clip.loop),
                    source.path);
      // The mean albedo over the faces: the peer's shader has one colour per mesh.
      glm::vec3 albedo(0.0f);
      for (uint32_t t = 0; t < posed.triangles.size(); ++t) albedo += posed.albedoAt(t, 1.0f / 3.0f, 1.0f / 3.0f);
      albedo /= float(std::max<size_t>(posed.triangles.size(), 1));
      const std::vector<MeshLod> lods = simplifiedLods(posed, kLodRatios);
      const uint32_t index = meshes.addMesh(lods, albedo);
      if (index == 0)
        for (const MeshLod& l : lods) peer.lod_triangles.push_back(uint32_t(l.mesh.triangles.size()));
      peer.frame_bytes.push_back(meshes.gpuBytes(index));
      peer.radii.push_back(radius);
    }
  MeshLod ground{sceneMesh(scene.meshes.at(0).source), 0.0f};
  if (ground.mesh.corner_normals.size() != ground.mesh.triangles.size() * 3) computeCornerNormals(ground.mesh);
  peer.ground = meshes.addMesh(std::span(&ground, 1), scene.meshes.at(0).albedo);
  float ground_radius = 0.0f;
  for (const glm::vec3& p : ground.mesh.positions) ground_radius = std::max(ground_radius, glm::length(p));
  peer.radii.push_back(ground_radius);
  return peer;
}

// The scene's ground slab (crowdScene's one mesh, placed by a translation and a scale, no
// rotation) as an instance of the peer's ground mesh.
shader::InstanceData groundInstance(const Scene& scene, uint32_t ground_mesh) {
  const glm::mat4& m = scene.meshes.at(0).model;
  const glm::vec3 scale(glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])), glm::length(glm::vec3(m[2])));
  return {glm::vec4(glm::vec3(m[3]), 0.0f), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f), glm::vec4(scale, float(ground_mesh)),
          glm::uvec4(0)};
}

struct PeerFrames {
  double frame_ms = NAN;
  size_t drawn = 0;  // characters
  uint64_t triangles = 0;
  std::string lod_instances;  // per LOD, "a/b/c/d"
};

// Seconds (for the ETA only; a rough fit to this machine's runs): the bake, and a frame of each
// side, the impostors' set by the pixels (their tiled pass), the peer's by the characters.
constexpr double kBakeSeconds = 8.0;
double estimatedFrameSeconds(int characters, const AnimationOptions& o) {
  const double impostor = 0.9 * double(o.width) * o.height / (1024.0 * 768.0) + 1e-6 * characters;
  const double peer = 2e-3 + 1.6e-6 * characters;
  return impostor + peer;
}

// The crowd of `scene` drawn by the peer at the times runScene renders it.
PeerFrames runPeer(const Scene& scene, const std::vector<Pack>& packs, const PeerMeshes& peer, InstancedMeshes& meshes,
                   const AnimationOptions& o, const std::string& image) {
  const Animation& animation = *packs.at(0).manifest.animation;
  SceneInstances characters(scene, packs);
  std::vector<shader::InstanceData> drawn;
  VisibleSet visible;
  VisibilityScratch scratch;
  const shader::InstanceData ground = groundInstance(scene, peer.ground);
  auto frameAt = [&](double time_s) {
    const std::vector<shader::InstanceData>& all = characters.at(time_s);
    const std::vector<InstancePlayback>& playbacks = characters.playbacks();
    drawn.assign(all.begin(), all.end());
    for (size_t i = 0; i < all.size(); ++i)
      drawn[i].scale_pack.w = float(framePick(animation, playbackOf(all[i], playbacks, i), characters.shownTime()).frame_a);
    drawn.push_back(ground);
    const Camera camera = cameraAt(scene, time_s);
    const glm::mat4 view = camera.view();
    const glm::mat4 view_proj = camera.projection(float(meshes.width()) / float(meshes.height())) * view;
    cullAndSortFrontToBack(drawn, peer.radii, view, view_proj, visible, scratch);
    meshes.render(camera, scene.light, visible, float(o.lod_error_px), scene.background);
    return meshes.lastTimes().total_ms;
  };
  frameAt(0.0);  // untimed, as runScene's first frame
  std::vector<double> ms;
  const double fps = SceneRunOptions{}.frames_per_second;  // what runScene steps by
  for (int f = 0; f < o.frames; ++f) ms.push_back(frameAt(f / fps));
  PeerFrames out;
  out.frame_ms = median(ms);
  // The characters' figures, the ground slab's left out.
  out.drawn = visible.pack_offsets.at(peer.ground);
  const bool ground_drawn = visible.pack_offsets.at(peer.ground + 1) > out.drawn;
  out.triangles = meshes.lastTriangles() - (ground_drawn ? meshes.triangleCount(peer.ground, 0) : 0);
  std::vector<uint64_t> lod_instances = meshes.lastLodInstances();
  if (ground_drawn) --lod_instances.at(0);
  for (uint64_t c : lod_instances) out.lod_instances += (out.lod_instances.empty() ? "" : "/") + std::to_string(c);
  if (!image.empty()) writeColorImage(image, meshes.readColor());
  return out;
}

int runAnimation(AnimationOptions o) {
  if (o.quick) {  // small defaults; flags given explicitly still win
    if (!o.counts_flag->count()) o.counts = {500, 2000};
    if (!o.width_flag->count()) o.width = 320;
    if (!o.height_flag->count()) o.height = 240;
    if (!o.frames_flag->count()) o.frames = 2;
  }
  if (o.counts.empty()) throw InputError("--counts", "expected at least one count");
  for (int n : o.counts)
    if (n < 1 || n > 4000000) throw InputError("--counts", "expected counts in 1..4000000, got " + std::to_string(n));
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError("--width/--height", "expected 16..8192");
  if (o.frames < 1 || o.frames > 1000) throw InputError("--frames", "expected 1..1000");
  if (!(o.lod_error_px > 0) || !std::isfinite(o.lod_error_px))
    throw InputError("--lod-error", "expected a positive number of pixels");
  checkOutputFolders({o.csv, o.plot});
  if (!o.images.empty() && !fs::is_directory(o.images)) throw InputError(o.images, "no such folder");
  std::sort(o.counts.begin(), o.counts.end());

  // The demo's pack (baked into the demo cache if it is not there).
  std::vector<Pack> packs;
  const Scene first_scene = crowdScene({o.counts[0], o.width, o.height, o.seed}, packs);
  const BakeSettings bake_settings = crowdCharacterBake();
  const Pack& pack = packs.at(0);
  const Animation& animation = pack.manifest.animation.value();
  const bool has_planar = pack.planar_atlas.resolution > 0, has_cube = pack.cube && pack.cube->resolution > 0;
  const std::string drawn_representation = automaticRepresentation(pack.manifest.report, has_planar, has_cube);
  const uint64_t atlas_gpu_bytes = packGpuBytes(pack, drawn_representation == "cube");
  const RepresentationReport* report = reportFor(pack.manifest.report, drawn_representation);

  const uint32_t width = uint32_t(o.width), height = uint32_t(o.height);
  VulkanContext ctx(ContextOptions{});
  InstancedMeshes meshes(ctx, width, height);
  const PeerMeshes peer = addPeerMeshes(pack, first_scene, meshes);

  auto join = [](const auto& values) {
    std::string s;
    for (const auto& v : values) s += (s.empty() ? "" : ",") + Cell(v).text();
    return s;
  };
  std::vector<Setting> settings = {
      {"character", crowdCharacterSource().string() + ", " + std::to_string(animation.frame_count) +
                        " atlas frames, settings '" + pack.manifest.settings + "'"},
      {"impostor", "the crowd demo (runScene), drawing " + drawn_representation + " (auto), " +
                       (report ? "worst-view IoU " + Cell(report->silhouette_iou, 4).text() + ", colour error " +
                                     Cell(report->color_error, 3).text() + " levels: " +
                                     (meetsAccuracyBar(*report) ? "meets" : "misses") + " the accuracy bar"
                               : std::string("no bake report"))},
      {"peer", "InstancedMeshes, one mesh per atlas frame (the rig posed at its time), LODs " + join(peer.lod_triangles) +
                   " triangles (frame 0), the coarsest with error <= " + Cell(o.lod_error_px, 3).text() +
                   " px; each character the frame its playback shows (framePick frame a); the ground slab too "
                   "(timed, but left out of peer_triangles and peer_lod_instances)"},
      {"resolution", std::to_string(width) + "x" + std::to_string(height)},
      {"counts", join(o.counts)},
      {"frames", "1 untimed at t=0, then " + std::to_string(o.frames) + " timed at " +
                     Cell(SceneRunOptions{}.frames_per_second).text() + " fps (median, GPU timestamps)"},
      {"gpu_bytes_per_frame", "the drawn representation's GPU bytes over the atlas's frames (gutters and unused tiles "
                              "shared out)"},
      {"bake_s_per_frame", "one fresh bake of every clip (threads: all), its wall time over the atlas's frames"},
      {"seed", std::to_string(o.seed)},
  };
  printBenchHeader(stdout, "animation", ctx.deviceName(), settings);
  settings.insert(settings.begin(), Setting{"device", ctx.deviceName()});
  settings.insert(settings.begin(), Setting{"bench", "boxcast bench animation"});

  double total_work = kBakeSeconds;
  for (int n : o.counts) total_work += (o.frames + 1) * estimatedFrameSeconds(n, o);
  std::printf("  estimated time: %s (a rough model of this machine)\n", formatDuration(total_work).c_str());
  std::fflush(stdout);
  Progress progress("animation", total_work);

  const BakeTiming bake = timeFreshBake(bake_settings);
  std::string phases;
  for (const auto& [phase, seconds] : bake.phases)
    phases += (phases.empty() ? "" : ", ") + std::string(phase) + " " + Cell(seconds, 3).text() + " s";
  progress.step("fresh bake: " + Cell(bake.seconds, 3).text() + " s (" + phases + ")", kBakeSeconds);
  std::printf("  bake phases: %s\n", phases.c_str());
  std::fflush(stdout);
  settings.push_back({"bake phases", phases});

  Table table({"what", "clip", "frames", "gpu_bytes_per_frame", "mesh_bytes_per_frame", "bake_s_per_frame", "characters",
               "impostor_ms", "peer_ms", "peer_over_impostor", "impostor_drawn", "peer_drawn", "peer_triangles",
               "peer_lod_instances"});
  const double per_frame_s = bake.seconds / animation.frame_count;
  for (const ClipEntry& clip : animation.clips) {
    uint64_t mesh_bytes = 0;
    for (int f = clip.first_frame; f < clip.first_frame + clip.frame_count; ++f) mesh_bytes += peer.frame_bytes.at(size_t(f));
    table.addRow({"clip", clip.name, clip.frame_count, atlas_gpu_bytes / uint64_t(animation.frame_count),
                  mesh_bytes / uint64_t(clip.frame_count), Cell(per_frame_s, 3), Cell(NAN), Cell(NAN), Cell(NAN),
                  Cell(NAN), Cell(NAN), Cell(NAN), Cell(NAN), ""});
  }

  int status = 0;
  for (int n : o.counts) {
    const Scene scene = crowdScene({n, o.width, o.height, o.seed}, packs);
    const std::string stem = o.images.empty() ? "" : (fs::path(o.images) / ("crowd_" + std::to_string(n))).string();
    SceneRunOptions run;
    run.frames = o.frames;
    run.progress_seconds = 1e6;
    if (!stem.empty()) run.out = stem + "_impostor.png";
    SceneRunStats stats;
    status = std::max(status, runScene(scene, run, packs, &stats));
    const PeerFrames p = runPeer(scene, packs, peer, meshes, o, stem.empty() ? "" : stem + "_peer.png");
    table.addRow({"frame", "", Cell(NAN), Cell(NAN), Cell(NAN), Cell(NAN), n, Cell(stats.frame_ms_median, 4),
                  Cell(p.frame_ms, 4), Cell(p.frame_ms / stats.frame_ms_median, 3), uint64_t(stats.instances_drawn),
                  uint64_t(p.drawn), p.triangles, p.lod_instances});
    progress.step(std::to_string(n) + " characters: impostors " + Cell(stats.frame_ms_median, 4).text() +
                      " ms, peer " + Cell(p.frame_ms, 4).text() + " ms (x" +
                      Cell(p.frame_ms / stats.frame_ms_median, 3).text() + ")",
                  (o.frames + 1) * estimatedFrameSeconds(n, o));
  }

  printTableAndCsv(table, o.csv, settings);
  if (!o.plot.empty()) {
    std::vector<PlotPanel> panels = {
        {"frame time (GPU timestamps, median)", "characters", "ms per frame", true, true, {}, "top left"},
        {"peer / impostor frame time", "characters", "ratio", true, true, {}, "bottom right"}};
    panels[0].series.push_back(tableSeries(table, "impostors (crowd demo)", "characters", "impostor_ms", {{"what", "frame"}}));
    panels[0].series.push_back(tableSeries(table, "posed meshes, meshoptimizer LODs", "characters", "peer_ms", {{"what", "frame"}}));
    panels[1].series.push_back(tableSeries(table, "peer / impostor", "characters", "peer_over_impostor", {{"what", "frame"}}));
    // The goal for 250k characters: the impostors at least 4x faster than the peer.
    const std::vector<double> x = panels[1].series[0].x;
    if (!x.empty()) panels[1].series.push_back({"goal at 250k: 4", {x.front(), x.back()}, {4.0, 4.0}, 0, 2});
    writePlotAndPrint(o.plot, panels,
                      {"boxcast bench animation: " + ctx.deviceName() + ", " + std::to_string(width) + "x" +
                           std::to_string(height),
                       640, 480, 2});
  }
  return std::max(status, finishBench(progress, ctx.validationEnabled(), ctx.validationErrors()));
}

}  // namespace

Runner addBenchAnimation(CLI::App& bench) {
  auto o = std::make_shared<AnimationOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "animation", "the animated character's bytes and bake time per frame, and the crowd against posed meshes");
  o->counts_flag = cmd->add_option("--counts", o->counts, "character counts (default 10000,100000,250000)")->delimiter(',');
  std::tie(o->width_flag, o->height_flag) = addImageSizeFlags(cmd, o->width, o->height);
  o->frames_flag = cmd->add_option("--frames", o->frames, "timed frames per count, median reported (default 5)");
  cmd->add_option("--lod-error", o->lod_error_px, "peer: largest projected LOD error in pixels (default 1)");
  cmd->add_option("--seed", o->seed, "the crowd's (default 1)");
  cmd->add_option("--images", o->images, "a folder: each count's last frame as crowd_N_impostor.png and crowd_N_peer.png");
  cmd->add_flag("--quick", o->quick, "a small run for tests: 500 and 2000 characters at 320x240, 2 frames (unless given)");
  cmd->add_option("--csv", o->csv, "write the table as CSV");
  cmd->add_option("--plot", o->plot, "write a PNG plot (gnuplot)");
  return [o] { return runAnimation(*o); };
}

}  // namespace boxcast::cli
