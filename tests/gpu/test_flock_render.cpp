// The flock as the renderer draws it: a fish faces along its velocity (one boid with a known
// velocity against its mesh drawn with the transform that velocity implies), the animation frame
// drawn is the one the boid's phase selects, and the ground truth animates with the impostor:
// `render --mode mesh` of an animated pack draws the frame shown, and an animated real mesh (the
// corpus' armadillo, swimming) is held to the real-mesh accuracy bar frame by frame.
#include <algorithm>
#include <filesystem>
#include <string>

#include <OpenImageIO/imageio.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../unit/cli_fixture.h"
#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "core/accuracy_bar.h"
#include "core/mesh_writer.h"
#include "demo_scenes/creatures.h"
#include "demo_scenes/flock.h"
#include "render_compare.h"
#include "runtime/image_metrics.h"
#include "scene_runner/scene_instances.h"
#include "scene_runner/scene_runner.h"

namespace boxcast::test {
namespace {

constexpr uint32_t kSide = 256;
constexpr int kFrames = 8, kFps = 8;

Pack bakeFish(const std::filesystem::path& dir, bool animated) {
  BakeSettings settings;
  settings.planar.resolution = 128;
  settings.bake_cube = false;
  settings.report = false;
  if (animated) {
    settings.deform = Deformation::kSwim;
    settings.frame_count = kFrames;
    settings.frames_per_second = kFps;
  }
  return bakePackFromMesh(makeFish(0), "fish", dir, settings);
}

// A one-boid flock that flies straight at `velocity` (no rule has a weight), one step on.
Flock oneBoid(glm::vec3 position, glm::vec3 velocity) {
  FlockSettings s;
  s.count = 1;
  s.separation_weight = s.alignment_weight = s.cohesion_weight = 0.0f;
  s.domain_min = glm::vec3(-50.0f);
  s.domain_max = glm::vec3(50.0f);
  s.min_speed = 0.0f;
  s.threads = 1;
  Flock flock(s);
  flock.mutablePositions()[0] = position;
  flock.mutableVelocities()[0] = velocity;
  flock.step();
  flock.updateInstances();
  return flock;
}

// Model +x along `heading`, +y up, level: written here from the definition, not from the flock.
glm::mat4 facing(glm::vec3 heading) {
  const glm::vec3 x = glm::normalize(heading);
  const glm::vec3 z = glm::normalize(glm::cross(x, glm::vec3(0, 1, 0)));
  return glm::mat4(glm::mat3(x, glm::cross(z, x), z));
}

// `animation`: the pack's, to pose the instance at time_s as a scene's instances are posed
// (scene_runner/scene_instances.h); null: the instance as it is.
ImageComparison drawBoth(Renderer& renderer, const Camera& camera, const shader::InstanceData& instance,
                         uint32_t mesh, const glm::mat4& model, double time_s = 0.0,
                         const Animation* animation = nullptr) {
  VisibleSet one;
  one.instances = {instance};
  one.instances[0].scale_pack.w = 0.0f;
  if (animation) writePoses(one.instances, {}, {animation}, time_s);
  one.pack_offsets = {0, 1};
  FrameInput frame;
  frame.camera = camera;
  frame.impostors = &one;
  renderer.render(frame);
  const ColorImage color = renderer.readColor();
  const std::vector<float> depth = renderer.readViewDepth();
  frame.impostors = nullptr;
  frame.meshes = {{mesh, model, glm::vec3(1.0f)}};  // the fish's own colours (groundTruthTint)
  renderer.render(frame);
  return compareImages(color, depth, renderer.readColor(), renderer.readViewDepth());
}

TEST(FlockRender, AFishFacesAlongItsVelocity) {
  const auto dir = scratchFolder("flock_facing");
  const Pack pack = bakeFish(dir / "fish", false);
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kSide, kSide);
  renderer.addPack(pack);
  const uint32_t mesh = renderer.addMesh(makeFish(0));
  for (const glm::vec3& velocity : {glm::vec3(-2, 0.8f, 1.2f), glm::vec3(0.5f, -0.3f, -3), glm::vec3(3, 0, 0)}) {
    const Flock flock = oneBoid({0.3f, -0.2f, 0.1f}, velocity);
    const shader::InstanceData& boid = flock.instances()[0];
    const glm::vec3 at(boid.position_phase);
    const glm::mat4 model = glm::translate(glm::mat4(1.0f), at) * facing(velocity) *
                            glm::scale(glm::mat4(1.0f), glm::vec3(boid.scale_pack));
    // From the fish's side and a little above, where head and tail are told apart.
    const glm::vec3 side = glm::normalize(glm::cross(glm::normalize(velocity), glm::vec3(0, 1, 0)));
    const float size = boid.scale_pack.x * pack.manifest.box.diagonal();
    const Box around{at - glm::vec3(0.5f * size), at + glm::vec3(0.5f * size)};
    const Camera camera = cameraFor(around, side + glm::vec3(0, 0.4f, 0));
    const ImageComparison right = drawBoth(renderer, camera, boid, mesh, model);
    // The same fish turned round: what a wrong heading would look like.
    const glm::mat4 reversed = glm::translate(glm::mat4(1.0f), at) * facing(-velocity) *
                               glm::scale(glm::mat4(1.0f), glm::vec3(boid.scale_pack));
    const ImageComparison wrong = drawBoth(renderer, camera, boid, mesh, reversed);
    SCOPED_TRACE(testing::Message() << "velocity " << velocity.x << ", " << velocity.y << ", " << velocity.z);
    std::printf("facing (%.1f, %.1f, %.1f): IoU %.4f, depth %.5f of the diagonal; turned round: IoU %.4f\n",
                velocity.x, velocity.y, velocity.z, right.iou, right.median_depth_error / size, wrong.iou);
    EXPECT_GT(right.mesh_pixels, 1500u);
    EXPECT_GE(right.iou, 0.97);
    EXPECT_LE(right.median_depth_error / size, 0.005);
    EXPECT_LT(wrong.iou, right.iou - 0.05) << "the test must tell a fish from one turned round";
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

TEST(FlockRender, TheAnimationFrameDrawnIsTheOneItsPhaseSelects) {
  const auto dir = scratchFolder("flock_phase");
  const Pack pack = bakeFish(dir / "fish", true);
  ASSERT_TRUE(pack.manifest.animation.has_value());
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kSide, kSide);
  renderer.addPack(pack);
  const TriangleMesh rest = makeFish(0);
  std::vector<uint32_t> frames;
  for (int k = 0; k < kFrames; ++k) frames.push_back(renderer.addMesh(deformFrame(rest, Deformation::kSwim, k, kFrames)));
  // From above, where the sideways wave of the swim shows whole.
  const Camera camera = cameraFor(pack.manifest.box, glm::vec3(0.05f, 1, 0.02f));

  // A flock whose boids swim at different speeds, so their phases drift apart as they should.
  FlockSettings s;
  s.count = 40;
  s.threads = 1;
  s.animation_period_s = double(kFrames) / kFps;
  Flock flock(s);
  int checked = 0, distinct = 0;
  std::vector<bool> seen(kFrames, false);
  for (double t : {0.7, 3.1, 8.45}) {
    flock.advanceTo(t);
    for (uint32_t b = 0; b < 6; ++b) {
      const float phase = flock.instances()[b].position_phase.w;
      // Render in the middle of a frame's interval: shift the time, not the phase.
      const double u = (t + phase) * kFps;
      const double render_t = t + (0.5 - (u - std::floor(u))) / kFps;
      const int expected = animationFrameAt(render_t, phase, kFrames, kFps);
      // Posed as a scene's instances are, on the CPU (scene_runner/scene_instances.h).
      std::vector<shader::InstanceData> posed{{glm::vec4(0, 0, 0, phase), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)}};
      writePoses(posed, {}, {&*pack.manifest.animation}, render_t);
      const shader::InstanceData& instance = posed[0];
      double best_iou = -1.0, second_iou = -1.0;
      int best = -1;
      for (int k = 0; k < kFrames; ++k) {
        const ImageComparison c = drawBoth(renderer, camera, instance, frames[size_t(k)], glm::mat4(1.0f), render_t);
        if (c.iou > best_iou) {
          second_iou = best_iou, best_iou = c.iou, best = k;
        } else {
          second_iou = std::max(second_iou, c.iou);
        }
      }
      SCOPED_TRACE(testing::Message() << "t " << t << " boid " << b << " phase " << phase);
      EXPECT_EQ(best, expected);
      EXPECT_GE(best_iou, 0.97);
      if (checked == 0) std::printf("frame %d drawn: IoU %.4f against its mesh, %.4f against the next best\n", best, best_iou, second_iou);
      distinct += !seen[size_t(expected)];
      seen[size_t(expected)] = true;
      ++checked;
    }
  }
  EXPECT_GE(distinct, 4) << "the boids' phases should select several frames";
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

// Alpha coverage of a PNG written by `render`.
std::vector<uint8_t> coverage(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<uint8_t> rgba(size_t(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, rgba.data());
  std::vector<uint8_t> alpha(size_t(spec.width) * spec.height);
  for (size_t p = 0; p < alpha.size(); ++p) alpha[p] = rgba[p * spec.nchannels + 3] > 0;
  return alpha;
}

double iou(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  size_t both = 0, either = 0;
  for (size_t p = 0; p < a.size(); ++p) both += a[p] && b[p], either += a[p] || b[p];
  return either ? double(both) / double(either) : 1.0;
}

class AnimatedGroundTruth : public CliFixture {
 protected:
  // fish.pack: the slender fish baked with 8 swim frames at 8 fps.
  void bakeSwimmingFish(int resolution) {
    writeObj(makeFish(0), dir_ / "fish.obj");
    ASSERT_EQ(boxcast("bake fish.obj -o fish.pack --representation planar --resolution " + std::to_string(resolution) +
                      " --deform swim --frame-count 8 --fps 8").status, 0);
  }
};

// The report's own check: frames 2 and 6 of the mesh render were identical while the impostor's
// moved. Now each frame of `render --mode mesh` is the frame the impostor shows then.
TEST_F(AnimatedGroundTruth, RenderModeMeshDrawsTheFrameShown) {
  bakeSwimmingFish(128);
  const std::string view = " --eye 0.4,1.6,0.9 --target 0,0,0 --width 256 --height 256 --frames 8";
  ASSERT_EQ(boxcast("render --pack fish.pack --mode mesh --out mesh_%04d.png" + view).status, 0);
  ASSERT_EQ(boxcast("render --pack fish.pack --out impostor_%04d.png" + view).status, 0);
  std::vector<std::vector<uint8_t>> mesh, impostor;
  for (int f = 0; f < 8; ++f) {
    mesh.push_back(coverage(dir_ / framePath("mesh_%04d.png", f)));
    impostor.push_back(coverage(dir_ / framePath("impostor_%04d.png", f)));
  }
  // Frames f / 30 s at 8 fps: 2 is animation frame 0, 6 is frame 1.
  EXPECT_LT(iou(mesh[2], mesh[6]), 0.97) << "the mesh must move between animation frames";
  for (int f = 0; f < 8; ++f) {
    SCOPED_TRACE(f);
    EXPECT_GE(iou(mesh[size_t(f)], impostor[size_t(f)]), 0.97);
  }
  std::printf("mesh frames 2 and 6: IoU %.4f; mesh against impostor, frame 2: %.4f, frame 6: %.4f\n",
              iou(mesh[2], mesh[6]), iou(mesh[2], impostor[2]), iou(mesh[6], impostor[6]));
}

// An effect list without `animation` holds an animated pack still: every frame shows the frame
// of time 0; with it, the pack plays as without a list.
TEST_F(AnimatedGroundTruth, AnEffectListWithoutAnimationHoldsThePackStill) {
  bakeSwimmingFish(64);
  const std::string view = " --eye 0.4,1.6,0.9 --target 0,0,0 --width 128 --height 128 --frames 7";
  ASSERT_EQ(boxcast("render --pack fish.pack --effects self-shadowing --out still_%04d.png" + view).status, 0);
  ASSERT_EQ(boxcast("render --pack fish.pack --effects self-shadowing,animation --out play_%04d.png" + view).status,
            0);
  // Frames f / 30 s at 8 fps: 0 shows animation frame 0, 6 shows frame 1. (Files compared as
  // booleans: gtest would print a PNG's bytes.)
  const auto same = [&](const std::string& a, const std::string& b) { return slurp(dir_ / a) == slurp(dir_ / b); };
  EXPECT_TRUE(same(framePath("still_%04d.png", 0), framePath("still_%04d.png", 6)))
      << "held still, frame 6 is frame 0 pixel for pixel";
  EXPECT_LT(iou(coverage(dir_ / framePath("play_%04d.png", 0)), coverage(dir_ / framePath("play_%04d.png", 6))), 0.97)
      << "with animation listed, the fish swims";
  EXPECT_TRUE(same(framePath("still_%04d.png", 0), framePath("play_%04d.png", 0))) << "at time 0 both show one frame";
}

class FlockRuns : public CliFixture {
 protected:
  nlohmann::json stats(const std::string& file) { return nlohmann::json::parse(slurp(dir_ / file)); }
};

// The demo and a scene file run the flock through the scene runner: the counts drawn are the
// fish, the birds and, once released headless, the predator.
TEST_F(FlockRuns, DemoAndSceneFileRunTheFlockAndReleaseThePredator) {
  ASSERT_EQ(boxcast("demo flock --boids 500 --frames 2 --width 256 --height 192 --stats-json calm.json").status, 0);
  EXPECT_EQ(stats("calm.json")["instances_total"], 500 + 100);  // birds: at least 100
  ASSERT_EQ(boxcast("demo flock --boids 500 --frames 2 --width 256 --height 192 --predator-at 0 "
                    "--stats-json chase.json --out chase.png").status, 0);
  EXPECT_EQ(stats("chase.json")["instances_total"], 500 + 100 + 1) << "the predator is drawn";
  EXPECT_TRUE(std::filesystem::exists(dir_ / "chase.png"));

  // The demo's effects: self-shadowing darkens the school, and draws the same fish.
  ASSERT_EQ(boxcast("demo flock --boids 500 --frames 1 --width 256 --height 192 --out plain.png").status, 0);
  ASSERT_EQ(boxcast("demo flock --boids 500 --frames 1 --width 256 --height 192 --effects self-shadowing,animation "
                    "--out shadowed.png").status, 0);
  EXPECT_EQ(coverage(dir_ / "plain.png"), coverage(dir_ / "shadowed.png"));
  EXPECT_NE(slurp(dir_ / "plain.png"), slurp(dir_ / "shadowed.png")) << "self-shadowing shows";

  writeObj(makeFish(0), dir_ / "fish.obj");
  ASSERT_EQ(boxcast("bake fish.obj -o fish.pack --representation planar --resolution 64 --deform swim "
                    "--frame-count 8 --fps 8").status, 0);
  write("school.json", R"({"camera": {"eye": [0, 10, 40], "target": [0, 0, 0]},
    "image": {"width": 256, "height": 192},
    "packs": [{"path": "fish.pack"}],
    "instances": [{"simulation": "flock", "count": 800, "seed": 3, "packs": [0],
                   "domain": {"min": [-15, -5, -15], "max": [15, 5, 15]},
                   "obstacles": [{"centre": [0, 0, 0], "radius": 3}],
                   "predator": {"released": true}}]})");
  ASSERT_EQ(boxcast("render school.json --frames 3 --stats-json school_stats.json").status, 0);
  const nlohmann::json s = stats("school_stats.json");
  EXPECT_EQ(s["instances_total"], 801);
  EXPECT_GT(s["instances_drawn"].get<int>(), 400);
  EXPECT_GT(s["covered_pixels"].get<int>(), 1000);
}

TEST(AnimatedRealMesh, ASwimmingArmadilloMeetsTheRealMeshBarFrameByFrame) {
  const TriangleMesh rest = loadMesh(corpusMeshPath("armadillo", BOXCAST_CORPUS_CACHE));
  constexpr int kRealFrames = 4, kRealFps = 4;
  BakeSettings settings;  // the defaults, planar, animated
  settings.bake_cube = false;
  settings.report = false;
  settings.deform = Deformation::kSwim;
  settings.frame_count = kRealFrames;
  settings.frames_per_second = kRealFps;
  const auto dir = scratchFolder("animated_armadillo");
  const Pack pack = bakePackFromMesh(rest, "armadillo", dir / "pack", settings);
  const Box box = pack.manifest.box;
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kSide, kSide);
  renderer.addPack(pack);
  std::vector<uint32_t> frames;
  for (int k = 0; k < kRealFrames; ++k) frames.push_back(renderer.addMesh(deformFrame(rest, Deformation::kSwim, k, kRealFrames)));
  const shader::InstanceData instance{glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)};
  for (int k = 0; k < kRealFrames; ++k) {
    const double t = (k + 0.5) / kRealFps;
    // The mesh the runner draws at t (the scene runner's rule, which the impostor's shader shares).
    const uint32_t shown = frames[size_t(animationFrameAt(t, 0.0f, kRealFrames, kRealFps))];
    double worst_iou = 1.0, worst_holes = 0.0, worst_depth = 0.0;
    for (const glm::vec3& view : fourteenViewDirections()) {
      const ImageComparison c =
          drawBoth(renderer, cameraFor(box, view), instance, shown, glm::mat4(1.0f), t, &*pack.manifest.animation);
      worst_iou = std::min(worst_iou, c.iou);
      worst_holes = std::max(worst_holes, c.hole_fraction);
      worst_depth = std::max(worst_depth, c.median_depth_error / box.diagonal());
    }
    std::printf("armadillo swimming, frame %d: worst IoU %.4f, holes %.4f %%, depth %.5f %% of the diagonal\n", k,
                worst_iou, 100.0 * worst_holes, 100.0 * worst_depth);
    SCOPED_TRACE(k);
    EXPECT_GE(worst_iou, kIouBar);
    EXPECT_LE(worst_holes, kHoleBar);
    EXPECT_LE(worst_depth, kDepthErrorBar);
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
