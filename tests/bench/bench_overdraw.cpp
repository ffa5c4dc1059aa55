// Overdraw: a block of heavily overlapping impostors, drawn with exact depth output (the tiled
// pass, the nearest-hit buffer's boxes in batches, or gl_FragDepth in one batch or in occlusion
// batches) and without depth output (early-z on the box faces), alternating in one run so the ratio is fair on a shared
// machine. Prints frame medians, the ratio to the
// no-depth baseline, and the fragments that marched per covered pixel (counting variant).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "baker/bake_pack.h"
#include "core/median.h"
#include "demo_scenes/asteroid.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"

using namespace boxcast;

namespace {

struct Variant {
  const char* name;
  bool write_depth;
  bool nearest_hit;
  int batches;
  bool tiles = false;  // the tiled pass (the renderer's default for crowds); else boxes in batches

  ImpostorVariant impostor() const {
    ImpostorVariant iv;
    iv.write_depth = write_depth;
    iv.nearest_hit = nearest_hit;
    iv.occlusion_test = batches > 1;
    return iv;
  }
};


}  // namespace

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 24;  // side x side x side/2 asteroids
  const int frames = argc > 2 ? std::atoi(argv[2]) : 5;
  // Spacing between asteroid centres (their size is about 1): larger spreads them thinner.
  const float spacing = argc > 3 ? float(std::atof(argv[3])) : 1.6f;
  if (side < 2 || frames < 1 || !(spacing > 0.0f)) {
    std::fprintf(stderr, "usage: bench_overdraw [SIDE >= 2] [FRAMES >= 1] [SPACING > 0]\n");
    return 2;
  }
  const auto dir = std::filesystem::temp_directory_path() /
                   ("boxcast_bench_overdraw_" + std::to_string(getpid()));
  PlanarBakeSettings settings;
  settings.resolution = 128;
  const Pack pack = bakePackFromMesh(makeAsteroid(7, 4), "asteroid", dir, settings);

  // A block of asteroids a bit closer together than their size: every pixel is covered many times.
  std::vector<shader::InstanceData> all;
  for (int z = 0; z < side / 2; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const float s = 0.9f + 0.2f * float((x * 7 + y * 13 + z * 5) % 10) / 10.0f;
        all.push_back({glm::vec4(spacing * (x - side / 2), spacing * (y - side / 2),
                                 -1.25f * spacing * z, 0.0f),
                       glm::normalize(glm::vec4(x % 3, y % 5, 1.0f + z % 2, 2.0f)),
                       glm::vec4(s, s, s, 0.0f)});
      }
  Camera camera;
  camera.eye = {0.0f, 0.0f, spacing * side};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.1f;
  const uint32_t width = 640, height = 480;

  ContextOptions options;
  VulkanContext ctx(options);
  const Variant variants[] = {
      {"no depth output (baseline)", false, false, 1}, {"tiled pass (the default)", true, true, 0, true},
      {"nearest-hit, auto batches", true, true, 0},
      {"nearest-hit, 1 batch", true, true, 1},         {"nearest-hit, 4 batches", true, true, 4},
      {"nearest-hit, 8 batches", true, true, 8},       {"nearest-hit, 16 batches", true, true, 16},
      {"nearest-hit, 32 batches", true, true, 32},     {"nearest-hit, 64 batches", true, true, 64},
      {"gl_FragDepth, 1 batch", true, false, 1},       {"gl_FragDepth, 8 batches", true, false, 8},
      {"gl_FragDepth, 16 batches", true, false, 16}};
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const Variant& v : variants) {
    renderers.push_back(std::make_unique<Renderer>(ctx, width, height, v.impostor()));
    renderers.back()->addPack(pack);
    renderers.back()->setOcclusionBatches(v.batches);
    renderers.back()->setTiledPass(v.tiles);
  }
  VisibleSet visible;
  VisibilityScratch scratch;
  const std::vector<float> radii = renderers[0]->packRadii();
  cullAndSortFrontToBack(all, radii, camera.view(),
                         camera.projection(float(width) / height) * camera.view(), visible,
                         scratch);
  FrameInput frame;
  frame.camera = camera;
  frame.impostors = &visible;

  std::vector<std::vector<double>> ms(std::size(variants));
  for (auto& r : renderers) r->render(frame);  // warm-up: pipelines compile at their first draw
  for (int f = 0; f < frames; ++f)
    for (size_t v = 0; v < renderers.size(); ++v) {
      renderers[v]->render(frame);
      ms[v].push_back(renderers[v]->lastPassTimes().impostor_ms);
    }

  // Fragments that marched, per covered pixel: the same variants with the counter on.
  std::printf(
      "overdraw: %zu asteroids drawn, %ux%u on %s, %d frames each (median, impostor pass)\n",
      visible.instances.size(), width, height, ctx.deviceName().c_str(), frames);
  const double base = median(ms[0]);
  std::vector<float> reference;  // view depth of "gl_FragDepth, 1 batch": every fragment marched
  std::vector<std::vector<float>> depths;
  for (size_t v = 0; v < std::size(variants); ++v) {
    ImpostorVariant iv = variants[v].impostor();
    iv.count_fragments = true;
    Renderer counting(ctx, width, height, iv);
    counting.addPack(pack);
    counting.setOcclusionBatches(variants[v].batches);
    counting.setTiledPass(variants[v].tiles);
    counting.render(frame);
    const std::vector<float> depth = counting.readViewDepth();
    size_t covered = 0;
    for (float d : depth) covered += std::isfinite(d);
    if (std::string(variants[v].name) == "gl_FragDepth, 1 batch") reference = depth;
    std::printf("  %-28s %8.1f ms  x%.2f of baseline  %.2f shaded fragments per covered pixel\n",
                variants[v].name, median(ms[v]), median(ms[v]) / base,
                double(counting.lastShadedFragments()) / double(std::max<size_t>(covered, 1)));
    depths.push_back(depth);
  }
  // Exact depth output must agree with the variant that marches every fragment.
  for (size_t v = 1; v < std::size(variants); ++v) {
    size_t differ = 0;
    for (size_t i = 0; i < reference.size(); ++i) {
      const float a = depths[v][i], b = reference[i];
      if (std::isfinite(a) != std::isfinite(b) || (std::isfinite(a) && std::abs(a - b) > 1e-4f * b))
        ++differ;
    }
    std::printf("  %-28s %zu pixels differ from gl_FragDepth, 1 batch\n", variants[v].name, differ);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
