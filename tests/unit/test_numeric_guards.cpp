// Numbers that must never turn into garbage: a NaN depth in the nearest-hit word, the window's
// orbit with the eye on the target or zoomed in forever, and medians of empty samples. (Time past
// 2^24 s is in test_anim_atlas.cpp; undrawable instance scales in test_visibility.cpp.)
#include <bit>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/median.h"
#include "scene/camera.h"
#include "shaders/shared/nearest_word.h"

namespace boxcast {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The word impostor.frag hands to atomicMax: a NaN's bits (and +inf's, and a negative depth's)
// beat every valid depth's as integers, so each must give a word that never wins.
TEST(NearestHitWord, NoDepthButAValidOneCanWin) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const uint32_t colour = 0xff336699u;
  const uint64_t valid_far = shader::nearestHitWord(1e-6f, colour);  // reversed-Z: small is far
  for (float bad : {nan, -nan, inf, -inf, -1e-6f, -0.0f, std::bit_cast<float>(0x7f800001u)}) {
    SCOPED_TRACE(std::bit_cast<uint32_t>(bad));
    EXPECT_EQ(shader::nearestHitWord(bad, colour), 0u);
    EXPECT_LT(shader::nearestHitWord(bad, colour), valid_far);
  }
  // Valid depths keep their order and their colour; the near plane (1) and a hair past it too.
  float previous = 0.0f;
  for (float d : {1e-30f, 1e-6f, 0.25f, 0.5f, 1.0f, std::nextafter(1.0f, 2.0f)}) {
    EXPECT_GT(shader::nearestHitWord(d, colour), shader::nearestHitWord(previous, colour)) << d;
    EXPECT_EQ(uint32_t(shader::nearestHitWord(d, colour) & 0xffffffffu), colour);
    EXPECT_EQ(uint32_t(shader::nearestHitWord(d, colour) >> 32), std::bit_cast<uint32_t>(d));
    previous = d;
  }
}

// The window's orbit (Window::moveCamera): an eye on the target gave 0 / 0 = NaN in the pitch,
// and zooming in forever shrank the distance to 0.
TEST(OrbitCamera, EyeOnTheTargetOrZoomedInForeverStaysFinite) {
  for (const glm::vec3 target : {glm::vec3(0.0f), glm::vec3(1000.0f, -3.0f, 2.0f)}) {
    SCOPED_TRACE(target.x);
    Camera c;
    c.target = target;
    c.eye = target;
    orbitCamera(c, 0.3f, 0.2f, 1.0);
    EXPECT_TRUE(finite(c.eye));
    EXPECT_GT(glm::length(c.eye - c.target), 0.0f);
    EXPECT_TRUE(finite(glm::vec3(c.view()[0])));
    c.eye = target + glm::vec3(0.0f, 0.0f, 5.0f);
    for (int i = 0; i < 2000; ++i) orbitCamera(c, 0.01f, 0.0f, 3.0);  // 6000 wheel steps in
    EXPECT_TRUE(finite(c.eye));
    EXPECT_GE(glm::length(c.eye - c.target), minimumOrbitDistance(c.target) * 0.99f);
    const glm::mat4 view = c.view();
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(finite(glm::vec3(view[k]))) << k;
    // Looking straight down: pitch is clamped, yaw still defined.
    c.eye = target + glm::vec3(0.0f, 5.0f, 0.0f);
    orbitCamera(c, 0.5f, 1.0f, 0.0);
    EXPECT_TRUE(finite(c.eye));
  }
  // An ordinary orbit: the distance is kept, the zoom scales it by 0.9 a step.
  Camera c;
  c.eye = {0.0f, 0.0f, 10.0f};
  orbitCamera(c, 0.7f, -0.4f, 0.0);
  EXPECT_NEAR(glm::length(c.eye), 10.0f, 1e-4f);
  orbitCamera(c, 0.0f, 0.0f, 2.0);
  EXPECT_NEAR(glm::length(c.eye), 8.1f, 1e-4f);
}

TEST(Median, EmptySampleIsNaNNotARead) {
  EXPECT_TRUE(std::isnan(median({})));
  EXPECT_EQ(median({3.0}), 3.0);
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 2.0, 3.0}), 3.0);  // the upper of the two middle values
}

}  // namespace
}  // namespace boxcast
