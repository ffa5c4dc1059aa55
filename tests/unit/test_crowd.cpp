// The crowd (demo_scenes/crowd.h): characters stay on the plaza and clear of each other, walk and
// rest in turn, play the walk clip while they move and the stand clip while they rest, fade at
// every change of gait, and the same seed gives the same crowd.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "demo_scenes/crowd.h"

namespace boxcast {
namespace {

CrowdSettings smallCrowd() {
  CrowdSettings s;
  s.count = 300;
  s.seed = 3;
  s.walk_clip = 0;
  s.stand_clip = 1;
  s.lift = 0.9f;
  s.scale = 0.03f;
  return s;
}

TEST(Crowd, CharactersKeepToThePlazaAndClearOfEachOther) {
  Crowd crowd(smallCrowd());
  crowd.advanceTo(20.0);
  const float half = std::sqrt(4.0f * 300.0f) * 0.5f;
  float closest = 1e9f;
  const auto all = crowd.instances();
  for (size_t i = 0; i < all.size(); ++i) {
    const glm::vec3 p(all[i].position_phase);
    EXPECT_LE(std::abs(p.x), half + 1e-4f);
    EXPECT_LE(std::abs(p.z), half + 1e-4f);
    EXPECT_FLOAT_EQ(p.y, 0.9f);  // feet on the ground
    EXPECT_NEAR(glm::length(all[i].rotation), 1.0f, 1e-5f);
    for (size_t j = i + 1; j < all.size(); ++j)
      closest = std::min(closest, glm::length(glm::vec3(all[j].position_phase) - p));
  }
  std::printf("[crowd] closest pair after 20 s: %.3f m\n", closest);
  // A push, not a hard wall, and goals shared by chance: closer than keep_clear, not touching.
  EXPECT_GT(closest, 0.2f);
}

TEST(Crowd, TheGaitPicksTheClipAndEveryChangeFades) {
  CrowdSettings s = smallCrowd();
  Crowd crowd(s);
  size_t walking = 0, standing = 0, fading = 0;
  for (int t = 1; t <= 60; ++t) {
    crowd.advanceTo(0.5 * t);
    for (const InstancePlayback& p : crowd.playbacks()) {
      if (p.fade) {
        ++fading;
        EXPECT_NE(p.play.clip, p.fade->to.clip);
        EXPECT_FLOAT_EQ(float(p.fade->duration_s), s.fade_s);
        EXPECT_LE(p.fade->start_s, 0.5 * t);
        EXPECT_GT(p.fade->start_s, 0.5 * t - s.fade_s - 1e-9);
      } else {
        (p.play.clip == s.walk_clip ? walking : standing) += 1;
      }
    }
  }
  EXPECT_GT(walking, 0u);
  EXPECT_GT(standing, 0u);
  EXPECT_GT(fading, 0u);
  EXPECT_EQ(crowd.walking() > 0, true);
}

TEST(Crowd, TheSameSeedGivesTheSameCrowd) {
  Crowd a(smallCrowd()), b(smallCrowd());
  a.advanceTo(3.0);
  b.advanceTo(1.0);
  b.advanceTo(3.0);
  ASSERT_EQ(a.instances().size(), b.instances().size());
  for (size_t i = 0; i < a.instances().size(); ++i) {
    ASSERT_EQ(glm::vec3(a.instances()[i].position_phase), glm::vec3(b.instances()[i].position_phase)) << i;
    ASSERT_EQ(a.playbacks()[i].play.clip, b.playbacks()[i].play.clip) << i;
  }
}

}  // namespace
}  // namespace boxcast
