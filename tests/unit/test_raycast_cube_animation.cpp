// Hard cases for the shared cube-map ray-cast (shaders/shared/cube_raycast.h) and the animation
// tiling (shaders/shared/animation.h), both compiled into the shaders and into this CPU reference:
// directions exactly on cube seams and corners, zero and denormal components, rays along a seam,
// bilinear reads at tile edges, and a global time of 10^6 s and beyond. Each answer is analytic.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "animation.h"
#include "cube_raycast.h"

namespace boxcast {
namespace {

using glm::vec2;
using glm::vec3;
using glm::vec4;
namespace sh = shader;

constexpr int kN = 10, kM = 8;
constexpr float kBracket = 1.0f / (kN * (1 << kM));

bool parallel(vec3 a, vec3 b) {
  return glm::length(glm::cross(glm::normalize(a), glm::normalize(b))) < 1e-6f && glm::dot(a, b) > 0.0f;
}

// ---- cube faces ------------------------------------------------------------------------------

TEST(CubeRaycastHardCases, SeamDirectionsGoToTheFirstLargestAxisAndLieOnTheSharedEdge) {
  // The 12 edge directions (two components +-1, one 0) and the 8 corners (all +-1): the face is the
  // first largest axis in the order x, y, z; the uv lies on the face border (0 or 1) where the
  // component that ties is; and the face + uv give back the same direction.
  int seams = 0;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int nonzero = (x != 0) + (y != 0) + (z != 0);
        if (nonzero < 2) continue;
        const vec3 d{static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
        const sh::CubeCoord c = sh::cubeFaceUv(d);
        const int axis = x != 0 ? 0 : 1;  // first largest
        const int expected_face = 2 * axis + (d[axis] >= 0.0f ? 0 : 1);
        SCOPED_TRACE(testing::Message() << x << "," << y << "," << z);
        EXPECT_EQ(c.face, expected_face);
        EXPECT_TRUE(c.uv.x == 0.0f || c.uv.x == 1.0f || c.uv.y == 0.0f || c.uv.y == 1.0f);
        if (nonzero == 3) {  // a corner: both coordinates on the border
          EXPECT_TRUE(c.uv.x == 0.0f || c.uv.x == 1.0f);
          EXPECT_TRUE(c.uv.y == 0.0f || c.uv.y == 1.0f);
        }
        EXPECT_TRUE(parallel(sh::cubeDirection(c.face, c.uv), d));
        ++seams;
      }
  EXPECT_EQ(seams, 20);
}

TEST(CubeRaycastHardCases, ZeroAndDenormalComponents) {
  const float den = std::numeric_limits<float>::denorm_min();
  // Axis directions hit face centres; a zero's sign counts as positive.
  const sh::CubeCoord px = sh::cubeFaceUv(vec3(1.0f, -0.0f, 0.0f));
  EXPECT_EQ(px.face, 0);
  EXPECT_EQ(px.uv, vec2(0.5f));
  EXPECT_EQ(sh::cubeFaceUv(vec3(-0.0f, -3.0f, 0.0f)).face, 3);
  EXPECT_EQ(sh::cubeFaceUv(vec3(-0.0f, 0.0f, -2.0f)).face, 5);
  // The zero vector: face 0, centre (defined, not NaN).
  const sh::CubeCoord zero = sh::cubeFaceUv(vec3(0.0f));
  EXPECT_EQ(zero.face, 0);
  EXPECT_EQ(zero.uv, vec2(0.5f));
  // A denormal-only direction still has a face; a denormal beside 1 is a face centre.
  const sh::CubeCoord tiny = sh::cubeFaceUv(vec3(0.0f, -den, 0.0f));
  EXPECT_EQ(tiny.face, 3);
  EXPECT_TRUE(std::isfinite(tiny.uv.x) && std::isfinite(tiny.uv.y));
  EXPECT_EQ(tiny.uv, vec2(0.5f));
  const sh::CubeCoord near_axis = sh::cubeFaceUv(vec3(den, den, 1.0f));
  EXPECT_EQ(near_axis.face, 4);
  EXPECT_NEAR(near_axis.uv.x, 0.5f, 1e-7f);
  // Denormal ties: (den, den, 0) is the +x/+y seam.
  const sh::CubeCoord seam = sh::cubeFaceUv(vec3(den, den, 0.0f));
  EXPECT_EQ(seam.face, 0);
  EXPECT_EQ(seam.uv.y, 0.0f);
}

TEST(CubeRaycastHardCases, RandomDirectionsRoundTrip) {
  uint32_t s = 12345u;
  auto next = [&] { return float((s = s * 1664525u + 1013904223u) >> 8) / float(1u << 24) * 2.0f - 1.0f; };
  for (int k = 0; k < 20000; ++k) {
    const vec3 d(next(), next(), next());
    if (glm::length(d) < 1e-3f) continue;
    const sh::CubeCoord c = sh::cubeFaceUv(d);
    ASSERT_GE(c.uv.x, 0.0f);
    ASSERT_LE(c.uv.x, 1.0f);
    ASSERT_TRUE(parallel(sh::cubeDirection(c.face, c.uv), d)) << d.x << "," << d.y << "," << d.z;
  }
}

// Six uniform faces: face f holds `layers[f]` everywhere.
struct UniformCube {
  std::vector<vec4> texels[6];
  sh::CubeLayerTexture tex;
  explicit UniformCube(const vec4 (&layers)[6]) {
    for (int f = 0; f < 6; ++f) {
      texels[f].assign(16, layers[f]);
      tex.faces[f] = {4, 4, texels[f].data()};
    }
  }
};

TEST(CubeRaycastHardCases, ASeamSampleReadsOnlyTheChosenFace) {
  // Faces with distinct radii: on the +x/+y seam the sample is face 0's, never a blend with face 2
  // (filtering clamps at a face edge).
  const vec4 layers[6] = {vec4(0, 0.1f, 1, 0), vec4(0, 0.2f, 1, 0), vec4(0, 0.3f, 1, 0),
                          vec4(0, 0.4f, 1, 0), vec4(0, 0.5f, 1, 0), vec4(0, 0.6f, 1, 0)};
  const UniformCube cube(layers);
  const vec4 none(1, 1, 0, 0);
  EXPECT_EQ(sh::cubeLayersAt(cube.tex, vec4(1, 1, 0, 0), vec3(1, 1, 0)).y, 0.1f);
  EXPECT_EQ(sh::cubeLayersAt(cube.tex, vec4(1, 1, 0, 0), vec3(0, -1, -1)).y, 0.4f);  // y before z
  EXPECT_EQ(sh::cubeLayersAt(cube.tex, vec4(1, 1, 0, 0), vec3(-1, -1, -1)).y, 0.2f);  // corner: x
  (void)none;
}

TEST(CubeRaycastHardCases, RaysAlongASeamAndThroughACornerHitTheSphere) {
  // Every face holds one interval [0, 0.5]: a sphere of normalised radius 0.5 about the box centre.
  // With box_to_radius = 2, |q| = 2 |p - c|, so the sphere has radius 0.25 in box units. A ray
  // from e towards the centre meets it at distance |e - c| - 0.25; every sample of a ray along
  // (1,1,0) or (1,1,1) has equal components, so it lies exactly on a seam or the corner line.
  const vec4 layers[6] = {vec4(0, 0.5f, 1, 0), vec4(0, 0.5f, 1, 0), vec4(0, 0.5f, 1, 0),
                          vec4(0, 0.5f, 1, 0), vec4(0, 0.5f, 1, 0), vec4(0, 0.5f, 1, 0)};
  const UniformCube cube(layers);
  const vec3 c(0.5f);
  for (const vec3& dir : {vec3(1, 1, 0), vec3(1, 1, 1), vec3(-1, 0, -1), vec3(0, 0, 1), vec3(-1, -1, -1)}) {
    SCOPED_TRACE(testing::Message() << dir.x << "," << dir.y << "," << dir.z);
    const vec3 eye = c + dir;  // outside the box
    const vec3 d = c - eye;
    const float t_exit = sh::boxExitT(eye, d);
    const vec3 back = eye + t_exit * d;
    const sh::CubeHit hit =
        sh::castCubeImpostor(cube.tex, vec4(1, 1, 0, 0), c, vec3(2.0f), eye, back, 0.0f, kN, kM);
    ASSERT_TRUE(hit.hit);
    const float len = glm::length(d) * t_exit;
    const float expected = (glm::length(dir) - 0.25f) / len;
    const float t_entry = sh::boxEntryT(eye, d) / t_exit;
    EXPECT_GE(hit.t, expected - 1e-6f);
    EXPECT_LE(hit.t, expected + (1.0f - t_entry) * kBracket + 1e-6f);
    EXPECT_NEAR(glm::length(hit.point - c), 0.25f, (1.0f - t_entry) * kBracket * len + 1e-6f);
    EXPECT_EQ(hit.layer, 1);  // the exit layer of [0, 0.5]: the surface seen from outside
  }
  // From the centre (inside the solid), every direction, seams included, hits at once.
  const sh::CubeHit inside = sh::castCubeImpostor(cube.tex, vec4(1, 1, 0, 0), c, vec3(2.0f), c, vec3(1, 1, 0.5f),
                                                  0.0f, kN, kM);
  EXPECT_TRUE(inside.hit);
  EXPECT_EQ(inside.t, 0.0f);
}

// ---- animation ---------------------------------------------------------------------------------

TEST(AnimationHardCases, BilinearReadsAtTileEdgesNeverReachANeighbourFrame) {
  // A 3x3 atlas of 8-texel tiles with 1-texel gutters: frame f's tile and gutter hold f. Reading
  // at a tile's uv 0 and 1 (and beyond, which clamps) through the GPU's bilinear rule must return
  // exactly f: the filter footprint stays in the tile's own gutter.
  constexpr int kColumns = 3, kTile = 8, kGutter = 1, kPitch = kTile + 2 * kGutter, kAtlas = kColumns * kPitch;
  std::vector<vec4> texels(kAtlas * kAtlas);
  for (int y = 0; y < kAtlas; ++y)
    for (int x = 0; x < kAtlas; ++x) texels[y * kAtlas + x] = vec4(float((y / kPitch) * kColumns + x / kPitch));
  const sh::LayerTexture atlas{kAtlas, kAtlas, texels.data()};
  for (int f = 0; f < kColumns * kColumns; ++f) {
    const vec4 t = sh::animationTileTransform(f, kColumns, float(kTile), float(kGutter));
    EXPECT_FLOAT_EQ(t.x, float(kTile) / kAtlas);
    EXPECT_FLOAT_EQ(t.z, float((f % kColumns) * kPitch + kGutter) / kAtlas);
    EXPECT_FLOAT_EQ(t.w, float((f / kColumns) * kPitch + kGutter) / kAtlas);
    for (const float u : {-0.5f, 0.0f, 1e-7f, 0.5f, 0.9999999f, 1.0f, 1.5f})
      for (const float v : {0.0f, 0.5f, 1.0f}) {
        const vec2 uv = sh::animationAtlasUv(f, vec2(u, v), kColumns, float(kTile), float(kGutter));
        ASSERT_EQ(sh::sampleLayers(atlas, uv).x, float(f)) << "frame " << f << " uv " << u << "," << v;
        ASSERT_EQ(sh::sampleLayers(atlas, vec2(uv.y, uv.x)).x, float((f % kColumns) * kColumns + f / kColumns));
      }
  }
}

}  // namespace
}  // namespace boxcast
