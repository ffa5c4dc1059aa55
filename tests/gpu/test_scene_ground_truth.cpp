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

TEST(SceneGroundTruth, TheImpostorFrameMatchesTheSceneDrawnAsMeshes) {
  const fs::path dir = scratchFolder("scene_ground_truth");
  // Three packs, each found again by its recorded source: a corpus file, a procedural name, and a
  // procedural animated fish (8 swim frames).
  const fs::path armadillo = corpusMeshPath("armadillo", BOXCAST_CORPUS_CACHE);
  bakePackFromSource({armadillo, ""}, dir / "armadillo.pack", BakeSettings{});
  BakeSettings still;
  still.bake_cube = false;
  const std::string asteroid = std::string(kProceduralPrefix) + "asteroid:0";
  bakePackFromMesh(*proceduralMesh(asteroid), asteroid, dir / "asteroid.pack", still);
  BakeSettings swim = still;
  swim.planar.resolution = 128;
  swim.deform = Deformation::kSwim;
  swim.frame_count = 8;
  swim.frames_per_second = 8;
  const std::string fish = std::string(kProceduralPrefix) + "fish_slender";
  bakePackFromMesh(*proceduralMesh(fish), fish, dir / "fish.pack", swim);

  // A 4 x 4 x 4 block of each: turned at random, the fish at phases spread over the loop.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::ostringstream list;
  const float pack_scale[3] = {0.015f, 1.0f, 2.0f};  // armadillo's box is ~150 units, the others ~2
  for (int p = 0; p < 3; ++p)
    for (int i = 0; i < 64; ++i) {
      glm::vec4 q(unit(rng), unit(rng), unit(rng), unit(rng));
      if (glm::length(q) < 0.1f) q = glm::vec4(0, 0, 0, 1);
      q = glm::normalize(q);
      const float s = pack_scale[p];
      list << (p + i ? ", " : "") << "{\"pack\": " << p << ", \"position\": [" << (i % 4) * 2.5f - 3.75f + 11.0f * (p - 1)
           << ", " << (i / 4 % 4) * 2.5f - 3.75f << ", " << (i / 16) * 2.5f - 3.75f << "], \"rotation\": [" << q.x << ", "
           << q.y << ", " << q.z << ", " << q.w << "], \"scale\": [" << s << ", " << s << ", " << s
           << "], \"phase\": " << 0.125f * float(i % 8) << "}";
    }
  std::ofstream(dir / "scene.json") << R"({
    "camera": {"eye": [2, 6, 21], "target": [0, 0, 0], "fov": 50},
    "image": {"width": 480, "height": 256},
    "packs": [{"path": "armadillo.pack"}, {"path": "asteroid.pack", "albedo": [1, 0.9, 0.8]}, {"path": "fish.pack"}],
    "instances": [{"list": [)" << list.str() << R"(]}]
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

}  // namespace
}  // namespace boxcast::test
