// The shadow map's view (runtime/shadow_pass.h, fitShadowView) against its definition: every
// receiver's sphere inside the map across the light, depth 1 at the nearest caster and 0 behind the
// farthest receiver, linear along the light in between; windings kept; no map without receivers.
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_access.hpp>
#include <gtest/gtest.h>

#include "scene/camera.h"
#include "runtime/shadow_pass.h"

namespace boxcast {
namespace {

// A world point in the receivers' square: x, y in [-1, 1] across it, z the map's depth.
glm::vec3 mapPoint(const ShadowView& v, const glm::vec3& p) {
  const glm::vec4 c = v.cull_proj * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}

TEST(ShadowView, ReceiversFitTheMapAndDepthRunsFromTheNearestCasterToTheFarthestReceiver) {
  const glm::vec3 to_light = glm::normalize(glm::vec3(1.0f, 0.3f, 0.4f));
  const std::vector<WorldSphere> receivers = {{{0, 0, 0}, 10.0f}, {{20, 0, 5}, 1.0f}, {{-25, 1, -3}, 0.5f}};
  // One caster far toward the light, beyond the receivers, and one off the receivers' square.
  const glm::vec3 caster = glm::vec3(0, 0, 0) + 40.0f * to_light;
  const std::vector<WorldSphere> casters = {{caster, 2.0f}, {glm::vec3(500, -300, 200), 1.0f}};
  const ShadowView v = fitShadowView(to_light, receivers, casters, 1024);
  ASSERT_FALSE(v.empty);
  // Across the light: every receiver's sphere inside [-1, 1], and one of them touching an edge.
  const glm::vec3 across[2] = {glm::normalize(glm::cross(to_light, glm::vec3(0, 1, 0))),
                               glm::normalize(glm::cross(to_light, glm::cross(to_light, glm::vec3(0, 1, 0))))};
  float widest = 0.0f;
  for (const WorldSphere& s : receivers)
    for (const glm::vec3& a : across)
      for (float side : {-1.0f, 1.0f}) {
        const glm::vec3 q = mapPoint(v, s.centre + side * s.radius * a);
        EXPECT_LE(std::abs(q.x), 1.0f + 1e-5f);
        EXPECT_LE(std::abs(q.y), 1.0f + 1e-5f);
        widest = std::max({widest, std::abs(q.x), std::abs(q.y)});
      }
  EXPECT_GT(widest, 0.99f) << "the square is no larger than the receivers need (and its margin)";
  // Along the light: 1 at the near caster's nearest point, 0 at the farthest receiver's far point,
  // linear in between (a point halfway has depth one half), whatever the point across.
  EXPECT_NEAR(mapPoint(v, caster + 2.0f * to_light).z, 1.0f, 1e-5f);
  EXPECT_NEAR(mapPoint(v, glm::vec3(-25, 1, -3) - 0.5f * to_light).z, 0.0f, 1e-4f) << "the receiver farthest back";
  const float near_s = glm::dot(caster, to_light) + 2.0f, far_s = glm::dot(glm::vec3(-25, 1, -3), to_light) - 0.5f;
  EXPECT_NEAR(mapPoint(v, 0.5f * (near_s + far_s) * to_light + 3.0f * across[0]).z, 0.5f, 1e-4f);
  EXPECT_NEAR(v.depth_range, near_s - far_s, 1e-3f);
  // Texels: the square's width in the world (x's clip range 2 over its gradient) over the map's
  // size, which it fills without a pixel bound.
  EXPECT_EQ(v.used, 1024u);
  EXPECT_NEAR(v.texel_world * 1024.0f, 2.0f / glm::length(glm::vec3(glm::row(v.cull_proj, 0))), 1e-3f);
  // The caster off the square does not stretch the depth range.
  EXPECT_LT(v.depth_range, 100.0f);
}

TEST(ShadowView, TexelsAreNoFinerThanTheScreenNeedsAndTheSquareTakesTheMapsCorner) {
  const glm::vec3 to_light(0.0f, 1.0f, 0.0f);
  const std::vector<WorldSphere> receivers = {{{0, 0, 0}, 1.0f}};
  // A receiver 99 units from the eye (its sphere's nearest point), 0.001 units a pixel per unit:
  // a pixel there is 0.099 wide, so a texel of 0.099 / kShadowTexelsPerPixel, and the square's
  // side (2, with a margin of 4 texels in 2048) over it, rounded up: 81 texels with 4 per pixel.
  const ShadowView v = fitShadowView(to_light, receivers, {}, 2048, glm::vec3(0, 0, 100), 0.001f);
  const float texel = 0.099f / kShadowTexelsPerPixel;
  const uint32_t used = uint32_t(std::ceil(2.0f * (1.0f + 4.0f / 2048.0f) / texel));
  EXPECT_NEAR(v.texel_world, texel, 1e-6f);
  EXPECT_EQ(v.used, used);
  EXPECT_LT(used, 2048u / 8) << "the screen's bound saves most of the map here";
  // The square takes the map's first `used` texels: [-1, 1] across it is [-1, -1 + 2 used / 2048].
  for (const glm::vec3 corner : {glm::vec3(-1, -1, 0.5f), glm::vec3(1, 1, 0.5f)}) {
    const glm::vec4 world = glm::inverse(v.cull_proj) * glm::vec4(corner, 1.0f);
    const glm::vec4 map = v.view_proj * world;
    EXPECT_NEAR(map.x, corner.x < 0 ? -1.0f : -1.0f + 2.0f * float(used) / 2048.0f, 1e-5f);
    EXPECT_NEAR(map.y, corner.y < 0 ? -1.0f : -1.0f + 2.0f * float(used) / 2048.0f, 1e-5f);
    EXPECT_NEAR(map.z, 0.5f, 1e-6f);
  }
  // Near by, the map's size is the bound: the square fills it.
  EXPECT_EQ(fitShadowView(to_light, receivers, {}, 2048, glm::vec3(0, 0, 1.5f), 0.001f).used, 2048u);
}

TEST(ShadowView, WindingsKeepTheirSenseAsTheCamerasProjectionKeepsThem) {
  // A triangle seen from above by the light and by a camera there: the same signed area on both
  // framebuffers, so the passes' one front-face rule culls the same faces in both.
  const ShadowView v = fitShadowView(glm::vec3(0, 1, 0), std::vector<WorldSphere>{{{0, 0, 0}, 1.0f}}, {}, 256);
  Camera camera;
  camera.eye = {0.0f, 5.0f, 0.0f};
  camera.target = glm::vec3(0.0f);
  const glm::mat4 camera_view_proj = camera.projection(1.0f) * camera.view();
  auto signedArea = [](const glm::mat4& m) {
    glm::vec2 p[3];
    const glm::vec3 corners[3] = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}};
    for (int i = 0; i < 3; ++i) {
      const glm::vec4 c = m * glm::vec4(corners[i], 1.0f);
      p[i] = glm::vec2(c) / c.w;
    }
    return (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
  };
  const float map = signedArea(v.view_proj), view = signedArea(camera_view_proj);
  EXPECT_NE(map, 0.0f);
  EXPECT_EQ(map > 0.0f, view > 0.0f) << map << " " << view;
}

TEST(ShadowView, NoReceiverMeansNoMapAndEveryPointLit) {
  const ShadowView v = fitShadowView(glm::vec3(0, 1, 0), {}, std::vector<WorldSphere>{{{0, 0, 0}, 1.0f}}, 2048);
  EXPECT_TRUE(v.empty);
  shader::FrameUniforms u{};
  setShadowUniforms(v, 2048, u);
  EXPECT_EQ(u.shadow_map.x, 0.0f) << "shadow_map.glsl reads a size of 0 as no map";
}

}  // namespace
}  // namespace boxcast
