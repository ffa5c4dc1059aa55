// The nearest-hit pass (runtime/nearest_hit.h) against the path that marches every fragment and
// writes gl_FragDepth: a block of heavily overlapping, interpenetrating asteroids with a polygon
// sphere cutting through them, seen from outside and from an eye inside one of the boxes (the
// boxes the near plane cuts take the back-face path). Every batch count must give the same depth
// and colour as the reference, and the pass must really cull: fewer fragments march than with
// gl_FragDepth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "baker/bake_pack.h"
#include "demo_scenes/asteroid.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"
#include "runtime/small_instances.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

struct Frame {
  ColorImage color;
  std::vector<float> depth;
  uint64_t marched = 0;
  size_t small = 0;  // instances the small-instance pass ray-cast
  size_t tiled = 0;  // instances the tiled pass ray-cast
};

// An nx x ny x nz grid of asteroids, centred on the z axis, spaced closer than their size, each
// turned and scaled its own way.
std::vector<shader::InstanceData> asteroidGrid(int nx, int ny, int nz) {
  std::vector<shader::InstanceData> all;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const float s = 0.9f + 0.04f * float((x * 7 + y * 13 + z * 5) % 10);
        all.push_back({glm::vec4(1.5f * (x - 0.5f * float(nx - 1)), 1.5f * (y - 0.5f * float(ny - 1)), -1.8f * z, 0.0f),
                       glm::normalize(glm::vec4(x % 3, y % 5, 1.0f + z % 2, 2.0f)),
                       glm::vec4(s, s * 0.8f, s * 1.1f, 0.0f)});
      }
  return all;
}

// A 6 x 6 x 3 block: every pixel is covered many times.
std::vector<shader::InstanceData> asteroidBlock() { return asteroidGrid(6, 6, 3); }

// A camera at `eye` looking at `target`, with its near plane there.
Camera cameraAt(glm::vec3 eye, glm::vec3 target, float near_plane) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.near_plane = near_plane;
  return c;
}

// The block seen from outside, and from an eye among its front layer's boxes (inside at least one)
// with a near plane that cuts through the neighbours' boxes too.
Camera blockFromOutside() { return cameraAt({1.0f, 2.0f, 12.0f}, {0.0f, 0.0f, -1.5f}, 0.05f); }
// asteroidGrid(40, 30, 2) seen from afar: each asteroid a few pixels across.
Camera fieldFromAfar() { return cameraAt({1.0f, 2.0f, 60.0f}, {0.0f, 0.0f, -1.0f}, 0.05f); }
Camera blockFromInside() { return cameraAt({0.75f, 0.75f, 0.4f}, {0.0f, 0.0f, -4.0f}, 0.3f); }

class NearestHit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PlanarBakeSettings settings;
    settings.resolution = 128;
    pack_ = new Pack(
        bakePackFromMesh(makeAsteroid(7, 4), "asteroid", scratchFolder("nearest_hit"), settings));
  }
  static void TearDownTestSuite() { delete pack_; }

  // batches < 0: the reference (gl_FragDepth, one batch: every fragment marches). small_radius_px:
  // the small-instance pass's bound (runtime/small_instances.h; 0: none). tiles: the rest the near
  // plane leaves whole to the tiled pass (runtime/tiled_instances.h), else drawn as boxes.
  Frame render(VulkanContext& ctx, const Camera& camera, int batches,
               float small_radius_px = kSmallInstanceRadiusPixels,
               const std::vector<shader::InstanceData>& instances = asteroidBlock(), bool tiles = false) {
    // Linear + binary 10 + 8, which the tolerance below is derived from: the sample count of the
    // texel search follows the segment's length, which the two paths compute a rounding apart, so
    // its hits may sit a whole refined bracket apart. The corpus test (test_real_meshes.cpp) holds
    // the default search on this pass to the mesh.
    ImpostorVariant variant;
    variant.search = SearchMethod::linear_binary;
    variant.linear_steps = 10;
    variant.refine_steps = 8;
    variant.nearest_hit = batches >= 0;
    variant.count_fragments = true;
    Renderer renderer(ctx, 200, 150, variant);
    EXPECT_EQ(renderer.variant().nearest_hit, batches >= 0) << "lavapipe has 64-bit atomics";
    renderer.addPack(*pack_, glm::vec3(1.0f, 0.8f, 0.6f));
    renderer.setOcclusionBatches(std::max(batches, 0));
    renderer.setSmallInstanceRadius(small_radius_px);
    renderer.setTiledPass(tiles);
    const uint32_t sphere = renderer.addMesh(makeSphere(1.0f, 48));
    FrameInput frame;
    frame.camera = camera;
    frame.meshes.push_back(
        {sphere, glm::scale(glm::mat4(1.0f), glm::vec3(2.2f)), glm::vec3(0.3f, 0.5f, 0.8f)});
    VisibleSet visible;
    VisibilityScratch scratch;
    const std::vector<float> radii = renderer.packRadii();
    cullAndSortFrontToBack(instances, radii, camera.view(),
                           camera.projection(200.0f / 150.0f) * camera.view(), visible, scratch);
    EXPECT_GT(visible.instances.size(), 50u);
    frame.impostors = &visible;
    renderer.render(frame);
    EXPECT_EQ(renderer.nearestHitLastFrame(), batches >= 0);
    return {renderer.readColor(), renderer.readViewDepth(), renderer.lastShadedFragments(),
            renderer.lastSmallInstances(), renderer.lastTiledInstances()};
  }

  struct Differences {
    size_t covered = 0, depth = 0, color = 0;  // covered pixels; pixels whose depth or colour differs
    float worst_depth = 0.0f;                  // the largest depth difference where both are covered
  };
  // Pixels of `got` whose depth differs from `want`'s beyond `tolerance` (or one is covered and the
  // other not), and whose colour differs by more than `color_levels` in any of `channels`.
  static Differences differences(const Frame& got, const Frame& want, float tolerance, int color_levels,
                                 int channels) {
    Differences d;
    for (size_t i = 0; i < want.depth.size(); ++i) {
      const float a = got.depth[i], b = want.depth[i];
      d.covered += std::isfinite(b);
      if (std::isfinite(a) != std::isfinite(b) || (std::isfinite(b) && std::abs(a - b) > tolerance)) ++d.depth;
      if (std::isfinite(a) && std::isfinite(b)) d.worst_depth = std::max(d.worst_depth, std::abs(a - b));
      for (int c = 0; c < channels; ++c)
        if (std::abs(int(got.color.rgba[i * 4 + c]) - int(want.color.rgba[i * 4 + c])) > color_levels) {
          ++d.color;
          break;
        }
    }
    return d;
  }

  // The hits' tolerance: see expectSame.
  static float depthTolerance() { return 2.0f * 1.1f * pack_->manifest.box.diagonal() / (10.0f * 256.0f); }

  static void expectSame(const Frame& got, const Frame& want, const std::string& what) {
    // Both march the same rays, but front faces find the segment's end by a slab test where the
    // reference takes the rasterised back face, so the samples sit a rounding apart and the hits
    // agree to the refinement's resolution: twice a segment (at most the largest instance's box
    // diagonal) over 10 linear steps and 2^8 bisections.
    const Differences d = differences(got, want, depthTolerance(), 1, 4);
    EXPECT_GT(d.covered, want.depth.size() / 2) << what << ": the block should fill most of the view";
    EXPECT_EQ(d.depth, 0u) << what << " worst " << d.worst_depth;
    EXPECT_EQ(d.color, 0u) << what;
  }

  // The compute passes find each pixel's ray from the pixel centre where the box pass takes the
  // rasteriser's interpolation: the rays differ by a rounding, and the hits of a pixel or two with
  // them (a silhouette texel either side, a normal a texel over). Pixels whose depth differs beyond
  // expectSame's tolerance or whose colour differs by more than 8 levels must stay under
  // max_fraction of the covered pixels (measured: none, or one, of 20,000-30,000).
  static void expectClose(const Frame& got, const Frame& want, const std::string& what, double max_fraction) {
    const Differences d = differences(got, want, depthTolerance(), 8, 3);
    std::printf("%s: %zu covered, depth differs at %zu, colour at %zu\n", what.c_str(), d.covered, d.depth, d.color);
    EXPECT_GT(d.covered, want.depth.size() / 3) << what;
    EXPECT_LE(double(d.depth), max_fraction * double(d.covered)) << what;
    EXPECT_LE(double(d.color), max_fraction * double(d.covered)) << what;
  }

  static Pack* pack_;
};

Pack* NearestHit::pack_ = nullptr;

TEST_F(NearestHit, EveryBatchCountGivesTheDepthAndColourOfMarchingEveryFragment) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  const Camera outside = blockFromOutside();
  const Frame reference = render(ctx, outside, -1);
  for (int batches : {1, 3, 16, 0}) {
    const Frame got = render(ctx, outside, batches);
    expectSame(got, reference, "outside, batches " + std::to_string(batches));
    EXPECT_LT(got.marched * 3, reference.marched) << "hidden fragments should skip the march";
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

TEST_F(NearestHit, AnEyeInsideABoxAndANearPlaneCuttingOthersStayExact) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  const Camera inside = blockFromInside();
  const Frame reference = render(ctx, inside, -1);
  for (int batches : {1, 4})
    expectSame(render(ctx, inside, batches), reference,
               "inside, batches " + std::to_string(batches));
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

// The small-instance pass (a compute pass that ray-casts instances a few pixels across) gives the
// frame of drawing them as boxes, and of the reference: far away, where most instances are small
// and the rest are boxes; with every instance small that the near plane leaves whole (an eye among
// the boxes: the ones it cuts stay boxes); and with the pass off, nothing goes to it.
TEST_F(NearestHit, TheSmallInstancePassGivesTheFrameOfTheBoxes) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  // A field of 40 x 30 x 2 asteroids seen from afar: each a few pixels across.
  const std::vector<shader::InstanceData> field = asteroidGrid(40, 30, 2);
  const Camera far_away = fieldFromAfar();
  const Frame reference = render(ctx, far_away, -1, 0.0f, field);
  const Frame boxes = render(ctx, far_away, 0, 0.0f, field);
  EXPECT_EQ(boxes.small, 0u);
  const Frame small = render(ctx, far_away, 0, 8.0f, field);
  EXPECT_GT(small.small, field.size() * 7 / 10) << "nearly every asteroid is a few pixels across";
  expectClose(boxes, reference, "far away, boxes", 0.001);
  expectClose(small, reference, "far away, small instances", 0.0002);
  expectClose(small, boxes, "far away, small instances against boxes", 0.0002);
  // Through a telescope: the same sizes on screen, the eye nine thousand radii from the volume
  // spheres the pass tests rays against, which a careless quadratic gets wrong. What is covered is
  // what counts here (a pixel centre's hit may be one asteroid or its neighbour).
  Camera farther = far_away;
  farther.eye = {150.0f, 300.0f, 9000.0f};
  farther.fov_y_degrees = 0.85f;
  farther.near_plane = 4.0f;
  const Frame speck_reference = render(ctx, farther, -1, 0.0f, field);
  const Frame specks = render(ctx, farther, 0, 8.0f, field);
  EXPECT_EQ(specks.small, field.size()) << "every asteroid is a speck";
  size_t covered = 0, either = 0;
  for (size_t i = 0; i < specks.depth.size(); ++i) {
    covered += std::isfinite(speck_reference.depth[i]);
    either += std::isfinite(speck_reference.depth[i]) != std::isfinite(specks.depth[i]);
  }
  std::printf("farther, specks: %zu covered, %zu covered by one only\n", covered, either);
  EXPECT_GT(covered, 800u);
  EXPECT_LE(double(either), 0.0005 * double(covered));

  // The block, close: the nearer part as boxes, the rest small; and with every instance small that
  // the near plane leaves whole, from an eye among them (the boxes it cuts stay boxes).
  const Camera outside = blockFromOutside();
  const Frame block_reference = render(ctx, outside, -1, 0.0f);
  const Frame mixed = render(ctx, outside, 0, 35.0f);
  EXPECT_GT(mixed.small, 20u);
  EXPECT_LT(mixed.small, 100u);
  expectClose(mixed, block_reference, "block, mixed", 0.0002);
  const Camera inside = blockFromInside();
  const Frame inside_reference = render(ctx, inside, -1, 0.0f);
  const Frame inside_small = render(ctx, inside, 4, 1000.0f);
  EXPECT_GT(inside_small.small, 20u);
  EXPECT_LT(inside_small.small, 108u) << "the boxes the near plane cuts";
  expectClose(inside_small, inside_reference, "inside, all small that the near plane leaves whole", 0.0002);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

// The tiled pass (a compute pass that bins instances into screen tiles and ray-casts each tile's
// pixels through its list, near to far) gives the frame of drawing them as boxes and of the
// reference: the block from outside, every instance tiled or with the small-instance pass beside
// it; an eye among the boxes (the ones the near plane cuts stay boxes, drawn first); the far field,
// with the small instances around the tiled ones. Hidden instances skip their march.
TEST_F(NearestHit, TheTiledPassGivesTheFrameOfTheBoxes) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  const std::vector<shader::InstanceData> block = asteroidBlock();
  const Camera outside = blockFromOutside();
  const Frame reference = render(ctx, outside, -1, 0.0f);
  const Frame boxes = render(ctx, outside, 0, 0.0f);
  const Frame tiled = render(ctx, outside, 0, 0.0f, block, true);
  EXPECT_EQ(boxes.tiled, 0u);
  EXPECT_GT(tiled.tiled, block.size() * 9 / 10) << "the block lies wholly in front of the near plane";
  EXPECT_EQ(tiled.small, 0u);
  expectClose(tiled, reference, "outside, all tiled", 0.0002);
  expectClose(tiled, boxes, "outside, all tiled against boxes", 0.0002);
  EXPECT_LT(tiled.marched * 3, reference.marched) << "hidden instances should skip the march";
  const Frame both = render(ctx, outside, 0, 35.0f, block, true);
  EXPECT_GT(both.small, 20u);
  EXPECT_GT(both.tiled, 20u);
  expectClose(both, reference, "outside, tiled and small", 0.0002);

  const Camera inside = blockFromInside();
  const Frame inside_reference = render(ctx, inside, -1, 0.0f);
  const Frame inside_tiled = render(ctx, inside, 0, 0.0f, block, true);
  EXPECT_GT(inside_tiled.tiled, 20u);
  EXPECT_LT(inside_tiled.tiled, 108u) << "the boxes the near plane cuts";
  expectClose(inside_tiled, inside_reference, "inside, tiled but what the near plane cuts", 0.0002);

  const std::vector<shader::InstanceData> field = asteroidGrid(40, 30, 2);
  const Camera far_away = fieldFromAfar();
  const Frame field_reference = render(ctx, far_away, -1, 0.0f, field);
  const Frame field_tiled = render(ctx, far_away, 0, 0.0f, field, true);
  EXPECT_EQ(field_tiled.tiled, field.size());
  expectClose(field_tiled, field_reference, "far away, all tiled", 0.0002);
  const Frame field_both = render(ctx, far_away, 0, 7.0f, field, true);
  std::printf("far away, tiled and small: %zu small, %zu tiled\n", field_both.small, field_both.tiled);
  EXPECT_GT(field_both.small, 100u);
  EXPECT_GT(field_both.tiled, 100u);
  expectClose(field_both, field_reference, "far away, tiled and small", 0.0002);
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

// FrameInput::ordered (every instance plus a draw order over them, as `render` and the demo draw)
// gives exactly the frame of the gathered VisibleSet, with the near plane cutting boxes too; a
// DrawOrder's instances are uploaded again only when their version changes.
TEST_F(NearestHit, ADrawOrderGivesTheFrameOfTheGatheredInstances) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, 200, 150);
  renderer.addPack(*pack_, glm::vec3(1.0f, 0.8f, 0.6f));
  const std::vector<float> radii = renderer.packRadii();
  // Reversed, so that the draw order is no identity.
  std::vector<shader::InstanceData> block = asteroidBlock();
  std::reverse(block.begin(), block.end());
  const Camera inside = blockFromInside();
  const Camera outside = blockFromOutside();
  VisibilityScratch scratch;
  auto renderGathered = [&](const Camera& camera) {
    VisibleSet visible;
    cullAndSortFrontToBack(block, radii, camera.view(), camera.projection(200.0f / 150.0f) * camera.view(),
                           visible, scratch);
    FrameInput frame;
    frame.camera = camera;
    frame.impostors = &visible;
    renderer.render(frame);
    return Frame{renderer.readColor(), renderer.readViewDepth(), 0};
  };
  DrawOrder order;
  auto renderOrdered = [&](const Camera& camera, uint64_t version) {
    cullAndSortDrawOrder(block, radii, camera.view(), camera.projection(200.0f / 150.0f) * camera.view(), order,
                         scratch);
    order.instances_version = version;
    FrameInput frame;
    frame.camera = camera;
    frame.ordered = &order;
    renderer.render(frame);
    return Frame{renderer.readColor(), renderer.readViewDepth(), 0};
  };
  auto expectIdentical = [](const Frame& got, const Frame& want, const std::string& what) {
    EXPECT_EQ(got.color.rgba, want.color.rgba) << what;
    EXPECT_EQ(got.depth, want.depth) << what;
  };
  for (const Camera* camera : {&inside, &outside}) {
    const std::string what = camera == &inside ? "inside" : "outside";
    const Frame gathered = renderGathered(*camera);
    expectIdentical(renderOrdered(*camera, 0), gathered, what + ", version 0");
    EXPECT_TRUE(renderer.nearestHitLastFrame());
    EXPECT_FALSE(order.order.empty());
    bool identity = true;
    for (uint32_t i = 0; i < order.order.size(); ++i) identity = identity && order.order[i] == i;
    EXPECT_FALSE(identity) << what;
  }
  // A fixed version: uploaded once, then reused; a move without a new version is not seen, a new
  // version is. Seen by the boxes: the tiled pass takes its rays from the instances it bins each
  // frame (their ray records, runtime/tiled_instances.h), not from the uploaded ones.
  renderer.setTiledPass(false);
  const Frame before = renderOrdered(outside, 7);
  expectIdentical(renderOrdered(outside, 7), before, "same version");
  for (shader::InstanceData& inst : block) inst.position_phase.y += 0.7f;  // the whole block moves up
  const Frame stale = renderOrdered(outside, 7);
  const Frame fresh = renderOrdered(outside, 8);
  const Frame moved = renderGathered(outside);  // (its upload replaces the buffer: last)
  EXPECT_NE(stale.depth, moved.depth) << "an unchanged version must not upload again";
  expectIdentical(fresh, moved, "new version");
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

}  // namespace
}  // namespace boxcast::test
