// Overdraw: a block of heavily overlapping impostors, drawn with exact depth output (occlusion
// batches, or a single batch) and without depth output (early-z on the box faces), alternating
// in one run so the ratio is fair on a shared machine. Prints frame medians, the ratio to the
// no-depth baseline, and the fragments that marched per covered pixel (counting variant).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "baker/bake_pack.h"
#include "demo_scenes/asteroid.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"

using namespace boxcast;

namespace {

struct Variant {
  const char* name;
  bool write_depth;
  int batches;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 24;  // side x side x side/2 asteroids
  const int frames = argc > 2 ? std::atoi(argv[2]) : 5;
  const auto dir = std::filesystem::temp_directory_path() / ("boxcast_bench_overdraw_" + std::to_string(getpid()));
  PlanarBakeSettings settings;
  settings.resolution = 128;
  const Pack pack = bakePackFromMesh(makeAsteroid(7, 4), "asteroid", dir, settings);

  // A block of asteroids a bit closer together than their size: every pixel is covered many times.
  std::vector<shader::InstanceData> all;
  for (int z = 0; z < side / 2; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const float s = 0.9f + 0.2f * float((x * 7 + y * 13 + z * 5) % 10) / 10.0f;
        all.push_back({glm::vec4(1.6f * (x - side / 2), 1.6f * (y - side / 2), -2.0f * z, 0.0f),
                       glm::normalize(glm::vec4(x % 3, y % 5, 1.0f + z % 2, 2.0f)), glm::vec4(s, s, s, 0.0f)});
      }
  Camera camera;
  camera.eye = {0.0f, 0.0f, 1.6f * side};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.1f;
  const uint32_t width = 640, height = 480;

  ContextOptions options;
  VulkanContext ctx(options);
  const Variant variants[] = {{"no depth output (baseline)", false, 1},
                              {"depth output, 1 batch", true, 1},
                              {"depth output, 4 batches", true, 4},
                              {"depth output, 8 batches", true, 8},
                              {"depth output, 16 batches", true, 16}};
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const Variant& v : variants) {
    ImpostorVariant iv;
    iv.write_depth = v.write_depth;
    iv.occlusion_test = v.batches > 1;
    renderers.push_back(std::make_unique<Renderer>(ctx, width, height, iv));
    renderers.back()->addPack(pack);
    renderers.back()->setOcclusionBatches(v.batches);
  }
  VisibleSet visible;
  VisibilityScratch scratch;
  const std::vector<float> radii = renderers[0]->packRadii();
  cullAndSortFrontToBack(all, radii, camera.view(), camera.projection(float(width) / height) * camera.view(),
                         visible, scratch);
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
  std::printf("overdraw: %zu asteroids drawn, %ux%u on %s, %d frames each (median, impostor pass)\n",
              visible.instances.size(), width, height, ctx.deviceName().c_str(), frames);
  const double base = median(ms[0]);
  for (size_t v = 0; v < std::size(variants); ++v) {
    ImpostorVariant iv;
    iv.write_depth = variants[v].write_depth;
    iv.occlusion_test = variants[v].batches > 1;
    iv.count_fragments = true;
    Renderer counting(ctx, width, height, iv);
    counting.addPack(pack);
    counting.setOcclusionBatches(variants[v].batches);
    counting.render(frame);
    size_t covered = 0;
    for (float d : counting.readViewDepth()) covered += std::isfinite(d);
    std::printf("  %-28s %8.1f ms  x%.2f of baseline  %.2f shaded fragments per covered pixel\n",
                variants[v].name, median(ms[v]), median(ms[v]) / base,
                double(counting.lastShadedFragments()) / double(std::max<size_t>(covered, 1)));
  }
  std::filesystem::remove_all(dir);
  return 0;
}
