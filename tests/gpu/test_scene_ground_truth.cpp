// A scene's ground truth: `render SCENE --mode mesh` draws every instance as its pack's source
// mesh (a corpus file, a procedural asteroid, an animated fish at the frame its phase picks), and
// the impostor frame of the same scene is held to it with the real-mesh bar: IoU, holes and the
// median depth error over an instance's box diagonal (core/accuracy_bar.h).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "baker/mesh_corpus.h"
#include "core/accuracy_bar.h"
#include "demo_scenes/procedural_meshes.h"
#include "render_compare.h"
#include "runtime/image_metrics.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

// Renders the scene in `dir` in `mode`, `frames` frames at 30 fps, and reads back the last.
RenderFiles render(const fs::path& dir, const std::string& mode, int frames) {
  const std::string cmd = "cd '" + dir.string() + "' && BOXCAST_VALIDATION=1 '" + BOXCAST_EXE +
                          "' render scene.json --mode " + mode + " --frames " + std::to_string(frames) + " --out " +
                          mode + ".png --depth-out " + mode + ".exr > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return readRenderFiles(dir / (mode + ".png"), dir / (mode + ".exr"));
}

// The procedural animated fish: 8 swim frames at 8 fps, a planar bake of 128 texels.
void bakeSwimmingFish(const fs::path& pack) {
  BakeSettings swim;
  swim.bake_cube = false;
  swim.planar.resolution = 128;
  swim.deform = Deformation::kSwim;
  swim.frame_count = 8;
  swim.frames_per_second = 8;
  const std::string fish = std::string(kProceduralPrefix) + "fish_slender";
  bakePackFromMesh(*proceduralMesh(fish), fish, pack, swim);
}

// The scene's instance list: a 4 x 4 x 4 block per pack (pack_scale[p] its scale, side by side
// along x), each instance turned at random, phases spread over 1 s (every frame of an 8 fps loop).
std::string instanceBlocks(const std::vector<float>& pack_scale) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::ostringstream list;
  const int packs = int(pack_scale.size());
  for (int p = 0; p < packs; ++p)
    for (int i = 0; i < 64; ++i) {
      glm::vec4 q(unit(rng), unit(rng), unit(rng), unit(rng));
      if (glm::length(q) < 0.1f) q = glm::vec4(0, 0, 0, 1);
      q = glm::normalize(q);
      const float s = pack_scale[size_t(p)];
      list << (p + i ? ", " : "") << "{\"pack\": " << p << ", \"position\": ["
           << (i % 4) * 2.5f - 3.75f + 11.0f * (float(p) - 0.5f * float(packs - 1)) << ", "
           << (i / 4 % 4) * 2.5f - 3.75f << ", " << (i / 16) * 2.5f - 3.75f << "], \"rotation\": [" << q.x << ", "
           << q.y << ", " << q.z << ", " << q.w << "], \"scale\": [" << s << ", " << s << ", " << s
           << "], \"phase\": " << 0.125f * float(i % 8) << "}";
    }
  return list.str();
}

TEST(SceneGroundTruth, TheImpostorFrameMatchesTheSceneDrawnAsMeshes) {
  const fs::path dir = scratchFolder("scene_ground_truth");
  // Three packs, each found again by its recorded source: a corpus file, a procedural name, and a
  // procedural animated fish.
  const fs::path armadillo = corpusMeshPath("armadillo", BOXCAST_CORPUS_CACHE);
  bakePackFromSource({armadillo, ""}, dir / "armadillo.pack", BakeSettings{});
  BakeSettings still;
  still.bake_cube = false;
  const std::string asteroid = std::string(kProceduralPrefix) + "asteroid:0";
  bakePackFromMesh(*proceduralMesh(asteroid), asteroid, dir / "asteroid.pack", still);
  bakeSwimmingFish(dir / "fish.pack");
  // The armadillo's box is ~150 units, the others ~2.
  std::ofstream(dir / "scene.json") << R"({
    "camera": {"eye": [2, 6, 21], "target": [0, 0, 0], "fov": 50},
    "image": {"width": 480, "height": 256},
    "packs": [{"path": "armadillo.pack"}, {"path": "asteroid.pack", "albedo": [1, 0.9, 0.8]}, {"path": "fish.pack"}],
    "instances": [{"list": [)" << instanceBlocks({0.015f, 1.0f, 2.0f}) << R"(]}]
  })";

  // Frame 3 at 30 fps: the fish show frames 0 to 7 by their phases.
  const RenderFiles impostor = render(dir, "impostor", 3);
  const RenderFiles mesh = render(dir, "mesh", 3);
  const ImageComparison c = compareImages(impostor.color, impostor.depth, mesh.color, mesh.depth);
  // The nearest instance box's world diagonal: the asteroid's at its scale is the smallest.
  const double diagonal = 2.0 * std::sqrt(3.0) * 1.0;
  std::printf("scene ground truth: IoU %.4f holes %.4f depth %.5f of a diagonal (%zu mesh pixels)\n", c.iou,
              c.hole_fraction, c.median_depth_error / diagonal, c.mesh_pixels);
  EXPECT_GT(c.mesh_pixels, 30000u) << "the instances cover the frame";
  // The bar, and just under what was measured (IoU 0.9942, holes 0.02 %, depth 0.008 %), so that
  // a regression of either side fails: the fish drawn at frame 0 whatever their phase give 0.956.
  EXPECT_GE(c.iou, std::max(kIouBar, 0.99));
  EXPECT_LE(c.hole_fraction, std::min(kHoleBar, 0.001));
  EXPECT_LE(c.median_depth_error / diagonal, std::min(kDepthErrorBar, 0.0003));
}

// The ray tracer's scene is the same ground truth: each fish traced as the frame its phase picks
// at time 0, as --mode mesh draws it (the rasteriser and the tracer agree to 0.9995 IoU on a still
// mesh: test_raytrace_vs_mesh.cpp).
TEST(SceneGroundTruth, TheRayTracerShowsEachFishInTheFrameItsPhasePicks) {
  const fs::path dir = scratchFolder("scene_ground_truth_traced");
  bakeSwimmingFish(dir / "fish.pack");
  std::ofstream(dir / "scene.json") << R"({
    "camera": {"eye": [1, 2, 8], "target": [0, 0, 0], "fov": 50},
    "image": {"width": 320, "height": 256},
    "packs": [{"path": "fish.pack"}],
    "instances": [{"list": [)" << instanceBlocks({2.0f}) << R"(]}]
  })";
  const RenderFiles traced = render(dir, "raytrace", 1);
  const RenderFiles mesh = render(dir, "mesh", 1);
  const ImageComparison c = compareImages(traced.color, traced.depth, mesh.color, mesh.depth);
  std::printf("traced against mesh, swimming fish: IoU %.4f holes %.4f (%zu mesh pixels)\n", c.iou, c.hole_fraction,
              c.mesh_pixels);
  EXPECT_GT(c.mesh_pixels, 15000u) << "the fish cover the frame";
  // Measured 0.9999; every fish traced in frame 0 gives 0.76.
  EXPECT_GE(c.iou, 0.999);
}

}  // namespace
}  // namespace boxcast::test
