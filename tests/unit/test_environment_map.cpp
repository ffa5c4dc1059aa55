// The environment's cube map (runtime/environment_map.h) against Vulkan's cube-map sampling rule
// (the spec's table of major axis and (sc, tc) per face): the direction through a texel centre of
// face f selects face f, and the rule's (s, t) for it are the texel's own.
#include <cmath>

#include <gtest/gtest.h>

#include "runtime/environment_map.h"

namespace boxcast {
namespace {

// Vulkan's selection: the face of the largest |component| (ties do not arise at texel centres
// here), and its (s, t) = ((sc / |ma|) + 1) / 2, ((tc / |ma|) + 1) / 2.
void vulkanFace(glm::vec3 d, int& face, float& s, float& t) {
  const glm::vec3 a = glm::abs(d);
  float sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x > 0 ? 0 : 1;
    sc = d.x > 0 ? -d.z : d.z, tc = -d.y, ma = a.x;
  } else if (a.y >= a.z) {
    face = d.y > 0 ? 2 : 3;
    sc = d.x, tc = d.y > 0 ? d.z : -d.z, ma = a.y;
  } else {
    face = d.z > 0 ? 4 : 5;
    sc = d.z > 0 ? d.x : -d.x, tc = -d.y, ma = a.z;
  }
  s = 0.5f * (sc / ma + 1.0f);
  t = 0.5f * (tc / ma + 1.0f);
}

TEST(EnvironmentMap, EachTexelsDirectionSamplesThatTexel) {
  for (int f = 0; f < 6; ++f)
    for (float s : {0.03f, 0.3f, 0.5f, 0.77f, 0.97f})
      for (float t : {0.02f, 0.4f, 0.5f, 0.61f, 0.99f}) {
        int face = -1;
        float s2 = 0.0f, t2 = 0.0f;
        vulkanFace(cubeTexelDirection(f, s, t), face, s2, t2);
        EXPECT_EQ(face, f) << s << " " << t;
        EXPECT_NEAR(s2, s, 1e-6f);
        EXPECT_NEAR(t2, t, 1e-6f);
      }
}

TEST(EnvironmentMap, TheCubeHoldsTheRadianceOfEachTexelsDirection) {
  // Radiance that tells directions apart: the direction itself, mapped to [0, 1].
  const EnvironmentCube cube = environmentCube([](glm::vec3 d) { return 0.5f * (d + 1.0f); }, 4);
  ASSERT_EQ(cube.texels.size(), 6u * 4 * 4);
  // Face +y (2), row 0, column 3: s = 7/8, t = 1/8: direction (0.75, 1, -0.75), normalised.
  const glm::vec3 d = glm::normalize(glm::vec3(0.75f, 1.0f, -0.75f));
  const glm::vec4 texel = cube.texels[(2 * 4 + 0) * 4 + 3];
  EXPECT_NEAR(texel.x, 0.5f * (d.x + 1.0f), 1e-6f);
  EXPECT_NEAR(texel.y, 0.5f * (d.y + 1.0f), 1e-6f);
  EXPECT_NEAR(texel.z, 0.5f * (d.z + 1.0f), 1e-6f);
  EXPECT_EQ(texel.w, 1.0f);
}

}  // namespace
}  // namespace boxcast
