// Depth that composes, and animation playback on the GPU.
//
// Composition: two interpenetrating impostors (a sphere and a torus, one of them rotated and
// scaled non-uniformly) and a polygon cube cutting through both are drawn together, and the same
// scene is drawn with every object as a polygon mesh (the ground truth). Each object has its own
// colour, so per pixel we can tell which one is in front: the front object must agree, and so
// must the view depth.
//
// Animation: an animated pack (a wobbling torus, 6 frames) drawn at the time of frame k must match
// the polygon mesh of frame k, for every k, after hours of global time, and with a per-instance
// phase that shifts the frame.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"
#include "scene_runner/scene_instances.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

// Which of the three colours dominates a pixel: 0 none, 1 red, 2 green, 3 blue.
int dominant(const ColorImage& img, size_t p) {
  if (img.rgba[p * 4 + 3] == 0) return 0;
  const int r = img.rgba[p * 4], g = img.rgba[p * 4 + 1], b = img.rgba[p * 4 + 2];
  if (r >= g && r >= b) return 1;
  return g >= b ? 2 : 3;
}

glm::mat4 modelOf(const shader::InstanceData& inst) {
  const glm::vec4 q = inst.rotation;
  return glm::translate(glm::mat4(1.0f), glm::vec3(inst.position_phase)) *
         glm::mat4_cast(glm::quat(q.w, q.x, q.y, q.z)) *
         glm::scale(glm::mat4(1.0f), glm::vec3(inst.scale_pack));
}

TEST(Composition, InterpenetratingImpostorsAndMeshesMatchTheAllMeshGroundTruth) {
  const auto dir = scratchFolder("composition");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 96, 48);
  const TriangleMesh cube = makeCube(1.0f);
  PlanarBakeSettings settings;
  settings.resolution = 256;
  const Pack sphere_pack = bakePackFromMesh(sphere, "sphere", dir / "sphere", settings);
  const Pack torus_pack = bakePackFromMesh(torus, "torus", dir / "torus", settings);

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, 320, 240);
  const glm::vec3 red(0.9f, 0.1f, 0.1f), green(0.1f, 0.9f, 0.1f), blue(0.1f, 0.1f, 0.9f);
  // Packs carry grey 0.75; the tint makes the impostor's albedo the mesh's colour.
  renderer.addPack(sphere_pack, red / 0.75f);
  renderer.addPack(torus_pack, green / 0.75f);
  const uint32_t sphere_mesh = renderer.addMesh(sphere), torus_mesh = renderer.addMesh(torus),
                 cube_mesh = renderer.addMesh(cube);

  const glm::quat tilt = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1.0f, 0.3f, 0.2f)));
  VisibleSet impostors;
  impostors.instances = {
      {glm::vec4(0.0f, 0.0f, 0.0f, 0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1.0f, 1.0f, 1.0f, 0.0f)},
      {glm::vec4(0.6f, 0.2f, 0.1f, 0.0f), glm::vec4(tilt.x, tilt.y, tilt.z, tilt.w),
       glm::vec4(1.3f, 0.9f, 1.1f, 1.0f)}};
  impostors.pack_offsets = {0, 1, 2};
  const glm::mat4 cube_model = glm::translate(glm::mat4(1.0f), glm::vec3(-0.4f, -0.3f, 0.5f)) *
                               glm::scale(glm::mat4(1.0f), glm::vec3(1.2f));

  size_t compared = 0;
  for (const glm::vec3& view : fourteenViewDirections()) {
    FrameInput frame;
    frame.camera.eye = glm::vec3(0.2f, 0.0f, 0.2f) + 5.0f * view;
    frame.camera.target = {0.2f, 0.0f, 0.2f};
    frame.camera.near_plane = 0.01f;
    frame.impostors = &impostors;
    frame.meshes = {{cube_mesh, cube_model, blue}};
    renderer.render(frame);
    const ColorImage mixed = renderer.readColor();
    const std::vector<float> mixed_depth = renderer.readViewDepth();

    frame.impostors = nullptr;
    frame.meshes = {{cube_mesh, cube_model, blue},
                    {sphere_mesh, modelOf(impostors.instances[0]), red},
                    {torus_mesh, modelOf(impostors.instances[1]), green}};
    renderer.render(frame);
    const ColorImage truth = renderer.readColor();
    const std::vector<float> truth_depth = renderer.readViewDepth();

    size_t covered = 0, same_front = 0, depth_ok = 0;
    for (size_t p = 0; p < truth_depth.size(); ++p) {
      const int want = dominant(truth, p);
      if (want == 0) continue;
      ++covered;
      same_front += dominant(mixed, p) == want;
      depth_ok += std::abs(mixed_depth[p] - truth_depth[p]) <= 0.02f;  // 0.5 % of the scene's size
    }
    SCOPED_TRACE(testing::Message() << "view (" << view.x << ", " << view.y << ", " << view.z << ")");
    ASSERT_GT(covered, 5000u);
    EXPECT_GE(double(same_front), 0.97 * double(covered));
    EXPECT_GE(double(depth_ok), 0.97 * double(covered));
    compared += covered;
  }
  EXPECT_GT(compared, 14u * 5000u);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

TEST(Animation, EachFramesTileMatchesThatFramesMeshAtAnyTimeAndPhase) {
  const auto dir = scratchFolder("animation");
  const TriangleMesh rest = makeTorus(1.0f, 0.4f, 64, 32);
  constexpr int kFrames = 6, kFps = 2;
  BakeSettings settings;
  settings.planar.resolution = 128;
  settings.bake_cube = false;
  settings.report = false;
  settings.deform = Deformation::kWobble;
  settings.frame_count = kFrames;
  settings.frames_per_second = kFps;
  const Pack pack = bakePackFromMesh(rest, "wobbling torus", dir / "pack", settings);
  ASSERT_TRUE(pack.manifest.animation.has_value());

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, 192, 192);
  renderer.addPack(pack);
  std::vector<uint32_t> frame_meshes;
  for (int k = 0; k < kFrames; ++k)
    frame_meshes.push_back(renderer.addMesh(deformFrame(rest, Deformation::kWobble, k, kFrames)));

  const double hours = 3600.0 * 24 * 30;  // a month in: no drift in the time -> frame mapping
  for (double base : {0.0, hours}) {
    for (int k = 0; k < kFrames; ++k) {
      for (float phase : {0.0f, 1.0f}) {  // a phase of 1 s is kFps frames later
        VisibleSet one;
        one.instances = {{glm::vec4(0.0f, 0.0f, 0.0f, phase), glm::vec4(0, 0, 0, 1), glm::vec4(1.0f)}};
        one.instances[0].scale_pack.w = 0.0f;
        one.pack_offsets = {0, 1};
        FrameInput frame;
        frame.camera = cameraFor(pack.manifest.box, glm::vec3(0.3f, 0.5f, 0.8f));
        // Middle of frame k's interval, so the test does not sit on a frame boundary.
        const double time_s = base + (k + 0.5) / kFps;
        writePoses(one.instances, {}, {&*pack.manifest.animation}, time_s);  // as a scene poses them
        frame.impostors = &one;
        renderer.render(frame);
        const ColorImage impostor = renderer.readColor();
        const std::vector<float> impostor_depth = renderer.readViewDepth();
        const int shown = (k + int(phase) * kFps) % kFrames;
        frame.impostors = nullptr;
        frame.meshes = {{frame_meshes[size_t(shown)], glm::mat4(1.0f), glm::vec3(0.75f)}};
        renderer.render(frame);
        const ViewComparison c =
            compareViews(impostor, impostor_depth, renderer.readColor(), renderer.readViewDepth());
        // The wrong frame would differ: frames of a wobble differ by far more than this.
        SCOPED_TRACE(testing::Message() << "time " << time_s << " phase " << phase << " frame " << shown);
        EXPECT_GE(c.iou, 0.97);
        EXPECT_LE(c.median_depth_error / pack.manifest.box.diagonal(), 0.01);
      }
    }
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

}  // namespace
}  // namespace boxcast::test
