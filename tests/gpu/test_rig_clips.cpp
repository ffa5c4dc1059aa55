// A rig's clips, baked and played: the skinned fish of tests/fish_gltf.h (two clips, one of them
// cubic-spline) baked into one pack with its clip table, its instances drawn by the impostor and
// by the ground truth posed exactly (`render --mode mesh`: each instance skinned at its own clip
// time, a fade's two poses blended before skinning), compared with the real-mesh bar at the
// frames the bake drew, halfway between them, and through a fade.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "core/accuracy_bar.h"
#include "render_compare.h"
#include "runtime/image_metrics.h"
#include "tests/fish_gltf.h"
#include "tests/test_models.h"
#include "tools/crowd_scene.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

// One instance's playback in the scene file: its clip, its phase (time offset, s), and a fade.
struct FishInstance {
  std::string clip;
  double phase = 0.0;
  std::string fade_to;
  double fade_start = 0.0, fade_duration = 1.0;
};

// How a scene's instances are laid out and seen: side by side along z, `spacing` apart, the camera
// at `eye` (relative to the row's middle) looking at `target` (likewise).
struct SceneLayout {
  std::string pack = "fish.pack";
  double spacing = 0.7;
  glm::vec3 eye{1.0f, 2.6f, 1.2f}, target{1.0f, 0.0f, 0.0f};
};

// The instances side by side, at scene time 0 (the phases and the fades' starts place each one at
// the moment it tests).
void writeScene(const fs::path& dir, const std::string& name, const std::vector<FishInstance>& fish,
                const SceneLayout& layout = {}) {
  std::ostringstream list;
  for (size_t i = 0; i < fish.size(); ++i) {
    const FishInstance& f = fish[i];
    list << (i ? ", " : "") << "{\"position\": [0, 0, " << layout.spacing * double(i) << "], \"clip\": \"" << f.clip
         << "\", \"phase\": " << f.phase;
    if (!f.fade_to.empty())
      list << ", \"fade\": {\"to\": \"" << f.fade_to << "\", \"phase\": " << f.phase << ", \"start\": " << f.fade_start
           << ", \"duration\": " << f.fade_duration << "}";
    list << "}";
  }
  const double z = 0.5 * layout.spacing * double(fish.size() - 1);
  std::ofstream out(dir / (name + ".json"));
  out << "{\"camera\": {\"eye\": [" << layout.eye.x << ", " << layout.eye.y << ", " << z + layout.eye.z
      << "], \"target\": [" << layout.target.x << ", " << layout.target.y << ", " << z + layout.target.z
      << "], \"fov\": 50}, \"image\": {\"width\": 360, \"height\": 240},"
      << " \"packs\": [{\"path\": \"" << layout.pack << "\"}],"
      << " \"instances\": [{\"list\": [" << list.str() << "]}]}";
}

struct Figures {
  ImageComparison c;
  double depth_over_diagonal = 0.0;
};

// The impostor of scene `impostor_scene` against the ground truth of `scene` (the same scene
// unless an alternative way of drawing it is measured).
Figures compareModes(const fs::path& dir, const std::string& scene, double diagonal,
                     const std::string& impostor_scene = "") {
  const RenderFiles impostor = renderSceneFile(dir, impostor_scene.empty() ? scene : impostor_scene, "impostor");
  const RenderFiles mesh = renderSceneFile(dir, scene, "mesh");
  Figures f;
  f.c = compareImages(impostor.color, impostor.depth, mesh.color, mesh.depth);
  f.depth_over_diagonal = f.c.median_depth_error / diagonal;
  std::printf("[rig clips] %-16s IoU %.4f, holes %.3f %%, depth %.5f of the diagonal, colour %.2f levels\n",
              scene.c_str(), f.c.iou, 100.0 * f.c.hole_fraction, f.depth_over_diagonal, f.c.mean_color_error);
  return f;
}

class RigClips : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratchFolder("rig_clips"));
    fish_ = new Fish(swimmingFish(5));
    // A fish of some girth: the bar here is about posing, not about a plank two texels thick.
    fish_->half_height = 0.2f;
    fish_->half_width = 0.15f;
    writeGltf(fishGltf(*fish_), *dir_ / "fish.gltf", GltfContainer::gltf_with_bin);
    BakeSettings settings;
    // The cube map: a planar bake along y cannot store the normals of the sides a box of a fish
    // shows from above (docs/results/rig_clips.md), and this test is about poses, not that.
    settings.bake_planar = false;
    settings.cube_resolution = 128;
    settings.frames_per_second = 24;
    const Pack pack = bakePackFromSource({*dir_ / "fish.gltf", ""}, *dir_ / "fish.pack", settings);
    animation_ = new Animation(*pack.manifest.animation);
    diagonal_ = pack.manifest.box.diagonal();
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete fish_;
    delete animation_;
  }
  static const ClipEntry& clip(const std::string& name) { return animation_->clips.at(size_t(findClip(*animation_, name))); }

  static fs::path* dir_;
  static Fish* fish_;
  static Animation* animation_;
  static double diagonal_;
};
fs::path* RigClips::dir_ = nullptr;
Fish* RigClips::fish_ = nullptr;
Animation* RigClips::animation_ = nullptr;
double RigClips::diagonal_ = 0.0;

TEST_F(RigClips, TheClipTableHoldsBothClipsAtTheirLengths) {
  ASSERT_EQ(animation_->source, "rig");
  ASSERT_EQ(animation_->clips.size(), fish_->clips.size());
  int first = 0;
  for (size_t c = 0; c < fish_->clips.size(); ++c) {
    const ClipEntry& e = animation_->clips[c];
    EXPECT_EQ(e.name, fish_->clips[c].name);
    EXPECT_EQ(e.first_frame, first);
    EXPECT_NEAR(e.duration_s(), fish_->clips[c].duration(), 1e-5);
    EXPECT_NEAR(e.frames_per_second, 24.0, 24.0 / e.frame_count);
    first += e.frame_count;
  }
  EXPECT_EQ(animation_->frame_count, first);
}

TEST_F(RigClips, EachFrameTheBakeDrewMatchesThePosedMesh) {
  std::vector<FishInstance> fish;
  for (const char* name : {"swim", "dart"}) {
    const ClipEntry& c = clip(name);
    for (int k : {1, c.frame_count / 2, c.frame_count - 1}) fish.push_back({name, k / c.frames_per_second});
  }
  writeScene(*dir_, "frames", fish);
  const Figures f = compareModes(*dir_, "frames", diagonal_);
  // The real-mesh bar, but for the colour: the cube map's shading of the fish's flat sides sits
  // just above the 4-level goal (docs/results/rig_clips.md).
  EXPECT_GE(f.c.iou, kIouBar);
  EXPECT_LE(f.c.hole_fraction, kHoleBar);
  EXPECT_LE(f.depth_over_diagonal, kDepthErrorBar);
  EXPECT_LE(f.c.mean_color_error, 5.0);
}

TEST_F(RigClips, HalfwayBetweenFramesTheBlendMatchesThePosedMesh) {
  std::vector<FishInstance> fish;
  for (const char* name : {"swim", "dart"}) {
    const ClipEntry& c = clip(name);
    for (int k : {1, c.frame_count / 2, c.frame_count - 2}) fish.push_back({name, (k + 0.5) / c.frames_per_second});
  }
  writeScene(*dir_, "between", fish);
  const Figures f = compareModes(*dir_, "between", diagonal_);
  // The alternative: the nearer frame alone (here the later one of the two, halfway).
  std::vector<FishInstance> nearest = fish;
  for (FishInstance& n : nearest) n.phase += 0.5 / clip(n.clip).frames_per_second;
  writeScene(*dir_, "between_nearest", nearest);
  compareModes(*dir_, "between", diagonal_, "between_nearest");
  // Short of the bar at 24 frames a second: the fish's tail moves a few pixels a frame, and the
  // dithered blend draws the two neighbouring frames, not the pose between them.
  EXPECT_GE(f.c.iou, 0.935);
  EXPECT_LE(f.c.hole_fraction, 0.016);
  EXPECT_LE(f.depth_over_diagonal, kDepthErrorBar);
  EXPECT_LE(f.c.mean_color_error, 9.5);
}

TEST_F(RigClips, AFadeFromOneClipToTheOtherMatchesTheBlendedPose) {
  // Each fish at another moment of a 1 s fade from swim into dart: 0 .. 1 of the way.
  // Far from the bar: the blended pose is neither clip's, and the dither draws both clips' frames
  // on shares of the pixels (the measured figures, per weight, and the alternative's beside them
  // in the output: docs/results/rig_clips.md).
  const struct {
    double w, iou, holes, depth, colour;
  } bounds[] = {{0.25, 0.46, 0.35, 0.0035, 12.5}, {0.5, 0.35, 0.47, 0.0075, 14.0}, {0.75, 0.50, 0.33, 0.0035, 10.5}};
  for (const auto& [w, iou, holes, depth, colour] : bounds) {
    std::vector<FishInstance> fish;
    for (int k = 0; k < 3; ++k) fish.push_back({"swim", 0.2 + 0.3 * k, "dart", -w, 1.0});
    const std::string name = "fade" + std::to_string(int(w * 100));
    writeScene(*dir_, name, fish);
    const Figures f = compareModes(*dir_, name, diagonal_);
    // The alternative: one clip alone, the one the fade weighs more.
    std::vector<FishInstance> alone;
    for (const FishInstance& i : fish) alone.push_back({w < 0.5 ? i.clip : i.fade_to, i.phase});
    writeScene(*dir_, name + "_switch", alone);
    compareModes(*dir_, name, diagonal_, name + "_switch");
    EXPECT_GE(f.c.iou, iou) << w;
    EXPECT_LE(f.c.hole_fraction, holes) << w;
    EXPECT_LE(f.depth_over_diagonal, depth) << w;
    EXPECT_LE(f.c.mean_color_error, colour) << w;
  }
}

TEST_F(RigClips, AClipTheScenesPackLacksIsNamed) {
  writeScene(*dir_, "badclip", {{"glide", 0.0}});
  const std::string cmd = "cd '" + dir_->string() + "' && '" + BOXCAST_EXE +
                          "' render badclip.json --out bad.png 2> err.txt > /dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  std::ifstream err(*dir_ / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("instances[0].list[0]"), std::string::npos) << text;
  EXPECT_NE(text.find("'glide'"), std::string::npos) << text;
  EXPECT_NE(text.find("swim"), std::string::npos) << text;  // the clips it has
}

// The crowd's character, Quake's sydney (MD2 vertex keys, 10 a second), against its posed mesh at
// its frames, between them and through a fade from run into pain; baked one frame a key (as `demo
// crowd` bakes it) and at 30 frames a second, to see how many frames a clip needs between keys.
TEST(RigClipsCharacter, TheCrowdsCharacterMatchesItsPosedMesh) {
  const fs::path dir = scratchFolder("rig_character");
  SceneLayout layout;
  layout.spacing = 60.0;  // model units: she stands about 58 tall
  layout.eye = {110.0f, 20.0f, 0.0f};
  layout.target = {0.0f, 0.0f, 0.0f};
  const struct {
    int fps;  // 0: one frame a key
    // Bounds close above what was measured (docs/results/rig_clips.md): frames, between, fade;
    // between frames and in the fade the planar pack's depths are blended (raycast.h,
    // sampleLayersPosed).
    double iou[3], holes[3], colour[3];
  } bakes[] = {{0, {0.945, 0.69, 0.69}, {0.003, 0.12, 0.11}, {5.2, 15.0, 13.5}},
               {30, {0.94, 0.85, 0.0}, {0.0025, 0.04, 1.0}, {5.4, 10.8, 1e9}}};
  for (const auto& bake : bakes) {
    BakeSettings settings;
    settings.bake_cube = false;
    settings.planar.resolution = 128;
    settings.clips = {"run", "pain"};
    settings.fit_to_mesh = false;
    if (bake.fps > 0) settings.frames_per_second = bake.fps;
    settings.clip_rate_given = bake.fps > 0;
    layout.pack = "sydney_" + std::to_string(bake.fps) + ".pack";
    const Pack pack = bakePackFromSource({assimpModel("MD2/sydney.md2"), ""}, dir / layout.pack, settings);
    const Animation& a = *pack.manifest.animation;
    const ClipEntry& run = a.clips.at(size_t(findClip(a, "run")));
    const double diagonal = pack.manifest.box.diagonal();
    std::vector<FishInstance> moments[3];
    for (int k : {1, run.frame_count / 2, run.frame_count - 1}) {
      moments[0].push_back({"run", k / run.frames_per_second});
      moments[1].push_back({"run", (k - 0.5) / run.frames_per_second});
      moments[2].push_back({"run", k / run.frames_per_second, "pain", -0.5, 1.0});
    }
    const char* names[3] = {"frames", "between", "fade50"};
    for (int m = 0; m < (bake.fps ? 2 : 3); ++m) {
      const std::string name = "sydney_" + std::to_string(bake.fps) + "fps_" + names[m];
      writeScene(dir, name, moments[m], layout);
      const Figures f = compareModes(dir, name, diagonal);
      if (m == 1) {  // the alternative: the nearer frame alone
        std::vector<FishInstance> nearest = moments[1];
        for (FishInstance& n : nearest) n.phase += 0.5 / run.frames_per_second;
        writeScene(dir, name + "_nearest", nearest, layout);
        compareModes(dir, name, diagonal, name + "_nearest");
      }
      EXPECT_GE(f.c.iou, bake.iou[m]) << name;
      EXPECT_LE(f.c.hole_fraction, bake.holes[m]) << name;
      EXPECT_LE(f.c.mean_color_error, bake.colour[m]) << name;
    }
  }
}

// The crowd's fade, frame by frame: its character baked as `demo crowd` bakes it, three of her
// running (at the start, middle and end of the run clip) and fading into stand over the crowd's
// 0.3 s, drawn at every 1/30 s of the fade, each moment against her mesh posed with the blended
// pose. The table it prints is docs/results/rig_clips.md's fade series.
TEST(RigClipsCharacter, TheCrowdsFadeFrameByFrame) {
  const fs::path dir = scratchFolder("rig_fade_series");
  SceneLayout layout;
  layout.spacing = 60.0;
  layout.eye = {110.0f, 20.0f, 0.0f};
  layout.target = {0.0f, 0.0f, 0.0f};
  layout.pack = "sydney.pack";
  const Pack pack = bakePackFromSource({assimpModel("MD2/sydney.md2"), ""}, dir / layout.pack, cli::crowdCharacterBake());
  const Animation& a = *pack.manifest.animation;
  const ClipEntry& run = a.clips.at(size_t(findClip(a, "run")));
  const double diagonal = pack.manifest.box.diagonal();
  constexpr double kFadeSeconds = 0.3;  // demo_scenes/crowd.h CrowdSettings::fade_s
  constexpr int kSteps = 9;             // 30 frames a second
  double worst_iou = 1.0, worst_colour = 0.0, sum_iou = 0.0;
  std::printf("[rig clips] the crowd's fade run -> stand, %d frames of %.3f s\n", kSteps + 1, kFadeSeconds / kSteps);
  for (int step = 0; step <= kSteps; ++step) {
    const double t = kFadeSeconds * step / kSteps;
    std::vector<FishInstance> moment;
    for (int k : {1, run.frame_count / 2, run.frame_count - 1})
      moment.push_back({"run", k / run.frames_per_second, "stand", -t, kFadeSeconds});
    const std::string name = "fade_" + std::to_string(step);
    writeScene(dir, name, moment, layout);
    const Figures f = compareModes(dir, name, diagonal);
    std::printf("[rig clips] fade t = %.3f s (weight %.3f): IoU %.4f, holes %.3f %%, colour %.2f\n", t,
                t / kFadeSeconds, f.c.iou, 100.0 * f.c.hole_fraction, f.c.mean_color_error);
    worst_iou = std::min(worst_iou, f.c.iou);
    worst_colour = std::max(worst_colour, f.c.mean_color_error);
    sum_iou += f.c.iou;
  }
  const double mean_iou = sum_iou / (kSteps + 1);
  std::printf("[rig clips] fade series: worst IoU %.4f, mean %.4f, worst colour %.2f\n", worst_iou, mean_iou,
              worst_colour);
  // Bounds close to what was measured (docs/results/rig_clips.md); far from the bar, which only
  // the fade's two ends meet.
  EXPECT_GE(worst_iou, 0.70);
  EXPECT_GE(mean_iou, 0.775);
  EXPECT_LE(worst_colour, 16.0);
}

}  // namespace
}  // namespace boxcast::test
