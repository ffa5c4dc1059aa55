// Hard cases for the shared ray-cast (shaders/shared/raycast.h, compiled into the fragment shader
// and into this CPU reference). Every test states the analytic answer: the entry t of a ray of
// known geometry, the depth of a layer, the t of a sphere texel. Layer textures are synthetic
// (exact contents known) or a real bake of an analytic sphere.
//
// Tolerances: the march takes N = 10 linear steps and M = 8 bisections (the shader defaults), so a
// hit on a segment of t-length L lies within L / (N 2^M) of the surface crossing, in t.
#include <unistd.h>

#include <cmath>
#include <limits>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"
#include "raycast.h"
#include "transform.h"

namespace boxcast {
namespace {

using glm::vec3;
using glm::vec4;
namespace sh = shader;

constexpr int kN = 10, kM = 8;
constexpr float kBracket = 1.0f / (kN * (1 << kM));  // per unit of marched t
const float kDenormal = std::numeric_limits<float>::denorm_min();

// A texture whose every texel holds `layers`: bilinear filtering returns exactly `layers`.
struct UniformLayers {
  std::vector<vec4> texels;
  sh::LayerTexture tex;
  explicit UniformLayers(vec4 layers, int size = 4) : texels(size_t(size) * size, layers) {
    tex = {size, size, texels.data()};
  }
};

const vec4 kSlab(0.25f, 0.75f, 1.0f, 0.0f);  // solid for depth in [0.25, 0.75], pair 1 empty

// ---- box entry and exit ---------------------------------------------------------------------

TEST(RaycastHardCases, ZeroDirectionComponentsAreSkippedNotDividedBy) {
  // o + t d with d = (0, 0, 2) from z = -1: enters z = 0 at t = 0.5, leaves z = 1 at t = 1.
  for (float zero : {0.0f, -0.0f, kDenormal, -kDenormal, 1e-38f, -1e-30f}) {
    const vec3 o(0.5f, 0.5f, -1.0f), d(zero, zero, 2.0f);
    SCOPED_TRACE(zero);
    EXPECT_EQ(sh::boxEntryT(o, d), 0.5f);
    EXPECT_EQ(sh::boxExitT(o, d), 1.0f);
  }
  // Above kParallelEpsilon the component counts: d.x = 1e-19 from x = 0.5 bounds nothing near.
  EXPECT_EQ(sh::boxEntryT(vec3(0.5f, 0.5f, -1.0f), vec3(1e-19f, 0.0f, 2.0f)), 0.5f);
}

TEST(RaycastHardCases, OriginOnASlabPlaneAnEdgeOrACorner) {
  // On the plane z = 0: looking in, entry 0 and exit 1 / d.z; looking out, both 0.
  EXPECT_EQ(sh::boxEntryT(vec3(0.3f, 0.6f, 0.0f), vec3(0.0f, 0.0f, 0.5f)), 0.0f);
  EXPECT_EQ(sh::boxExitT(vec3(0.3f, 0.6f, 0.0f), vec3(0.0f, 0.0f, 0.5f)), 2.0f);
  EXPECT_EQ(sh::boxEntryT(vec3(0.3f, 0.6f, 0.0f), vec3(0.0f, 0.0f, -1.0f)), 0.0f);
  EXPECT_EQ(sh::boxExitT(vec3(0.3f, 0.6f, 0.0f), vec3(0.0f, 0.0f, -1.0f)), 0.0f);
  // On the edge x = y = 0 along the diagonal of the face z = 0.5: exit at the opposite edge, t = 1.
  EXPECT_EQ(sh::boxEntryT(vec3(0.0f, 0.0f, 0.5f), vec3(1.0f, 1.0f, 0.0f)), 0.0f);
  EXPECT_EQ(sh::boxExitT(vec3(0.0f, 0.0f, 0.5f), vec3(1.0f, 1.0f, 0.0f)), 1.0f);
  // On the edge x = 0, z = 0, travelling along it (d.z = 0 with o.z = 0: 0 / 0 if not skipped).
  EXPECT_EQ(sh::boxEntryT(vec3(0.0f, 0.5f, 0.0f), vec3(1.0f, 0.0f, 0.0f)), 0.0f);
  EXPECT_EQ(sh::boxExitT(vec3(0.0f, 0.5f, 0.0f), vec3(1.0f, 0.0f, 0.0f)), 1.0f);
  EXPECT_EQ(sh::boxExitT(vec3(1.0f, 0.5f, 1.0f), vec3(-0.5f, 0.0f, 0.0f)), 2.0f);
  // Corner to corner: from (1,1,1) towards (0,0,0), entry 0, exit 1.
  EXPECT_EQ(sh::boxEntryT(vec3(1.0f), vec3(-1.0f)), 0.0f);
  EXPECT_EQ(sh::boxExitT(vec3(1.0f), vec3(-1.0f)), 1.0f);
  // From outside exactly through the corner (0,0,0): entry at t = 1, exit at the far corner t = 2.
  EXPECT_EQ(sh::boxEntryT(vec3(-1.0f), vec3(1.0f)), 1.0f);
  EXPECT_EQ(sh::boxExitT(vec3(-1.0f), vec3(1.0f)), 2.0f);
}

TEST(RaycastHardCases, GrazingEntryThroughASideFace) {
  // 0.005 degrees off the face x = 0: from x = -1e-5, d.x = tan(0.005 deg) = 8.7266e-5 per unit z,
  // so the ray enters through x = 0 at t = 1e-5 / 8.7266e-5 = 0.114592, at z = 0.3 + t = 0.414592:
  // inside the slab, so the hit is the entry point itself.
  const double slope = std::tan(0.005 * 3.141592653589793 / 180.0);
  const vec3 eye(-1e-5f, 0.5f, 0.3f), d(float(slope), 0.0f, 1.0f);
  const double t_entry = 1e-5 / slope;
  EXPECT_NEAR(sh::boxEntryT(eye, d), t_entry, 1e-5);
  const float t_exit = sh::boxExitT(eye, d);
  EXPECT_NEAR(t_exit, 0.7f, 1e-6f);  // leaves through z = 1
  const UniformLayers slab(kSlab);
  const sh::PlanarHit hit = sh::castPlanarImpostor(slab.tex, eye, eye + t_exit * d, 0.0f, 2, kN, kM);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t * t_exit, t_entry, 1e-5);
  EXPECT_NEAR(hit.point.z, 0.3 + t_entry, 1e-5);
  EXPECT_GE(hit.point.x, 0.0f);
}

// ---- the march on synthetic layers ----------------------------------------------------------

TEST(RaycastHardCases, AxisRaysThroughASlabHitItsNearFace) {
  const UniformLayers slab(kSlab);
  for (float tiny : {0.0f, kDenormal, -kDenormal, -0.0f}) {
    SCOPED_TRACE(tiny);
    // From z = -1 to the back face z = 1: box entry t = 0.5, face z = 0.25 at t = 0.625.
    sh::PlanarHit down = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, -1.0f), vec3(0.5f + tiny, 0.5f - tiny, 1.0f),
                                                0.0f, 2, kN, kM);
    ASSERT_TRUE(down.hit);
    EXPECT_NEAR(down.t, 0.625f, 0.5f * kBracket);
    EXPECT_GE(down.point.z, 0.25f);  // the returned sample is inside, never in empty space
    EXPECT_EQ(down.layer, 0);
    // From z = 2 to the back face z = 0: the face z = 0.75 at t = 1.25 / 2 = 0.625, layer 1.
    sh::PlanarHit up = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, 2.0f), vec3(0.5f - tiny, 0.5f, 0.0f), 0.0f, 2,
                                              kN, kM);
    ASSERT_TRUE(up.hit);
    EXPECT_NEAR(up.t, 0.625f, 0.5f * kBracket);
    EXPECT_LE(up.point.z, 0.75f);
    EXPECT_EQ(up.layer, 1);
  }
}

TEST(RaycastHardCases, CameraInsideTheBoxOrOnItsSurface) {
  const UniformLayers slab(kSlab);
  // Inside the box, in empty space at z = 0.1, looking +z to the back face: the face z = 0.25 is
  // 0.15 of the 0.9 to go, t = 1/6.
  sh::PlanarHit a = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, 0.1f), vec3(0.5f, 0.5f, 1.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(a.hit);
  EXPECT_NEAR(a.t, 0.15f / 0.9f, kBracket);
  // Inside the solid: the hit is the eye itself (t = 0), or the near plane where it cuts the solid.
  sh::PlanarHit b = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, 0.5f), vec3(0.9f, 0.5f, 1.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(b.hit);
  EXPECT_EQ(b.t, 0.0f);
  sh::PlanarHit c = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, 0.5f), vec3(0.9f, 0.5f, 1.0f), 0.2f, 2, kN, kM);
  ASSERT_TRUE(c.hit);
  EXPECT_EQ(c.t, 0.2f);
  // On the box face z = 0: the slab face z = 0.25 at t = 0.25.
  sh::PlanarHit d = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, 0.0f), vec3(0.5f, 0.5f, 1.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(d.hit);
  EXPECT_NEAR(d.t, 0.25f, kBracket);
  // Exactly on the solid's face z = 0.25 (the inside test is closed): hit at once.
  sh::PlanarHit e = sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, 0.25f), vec3(0.5f, 0.5f, 1.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(e.hit);
  EXPECT_EQ(e.t, 0.0f);
  // The near plane past the solid (z = -1 + 2 * 0.9 = 0.8 > 0.75) or past the back face: a miss.
  EXPECT_FALSE(sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, -1.0f), vec3(0.5f, 0.5f, 1.0f), 0.9f, 2, kN, kM).hit);
  EXPECT_FALSE(sh::castPlanarImpostor(slab.tex, vec3(0.5f, 0.5f, -1.0f), vec3(0.5f, 0.5f, 1.0f), 1.0f, 2, kN, kM).hit);
  // Solid up to the back face z = 1 and the near plane beyond it (t_near = 1.2, z = 1.4): nothing
  // in the box lies past the near plane, so a miss (marching back from z = 1.4 would "hit" z = 1).
  const UniformLayers to_back(vec4(0.25f, 1.0f, 1.0f, 0.0f));
  EXPECT_FALSE(sh::castPlanarImpostor(to_back.tex, vec3(0.5f, 0.5f, -1.0f), vec3(0.5f, 0.5f, 1.0f), 1.2f, 2, kN, kM).hit);
}

TEST(RaycastHardCases, GrazingRaysUnderAHundredthOfADegreeToALayerFace) {
  const UniformLayers slab(kSlab);
  const float slope = float(std::tan(0.005 * 3.141592653589793 / 180.0));  // 8.7266e-5
  // Rising towards z = 0.25 from 2e-4 below over x in [-1, 1]: reaches 0.25 - 2.55e-5 at the
  // back face, so it never touches the solid: a miss.
  const vec3 eye_a(-1.0f, 0.5f, 0.25f - 2e-4f);
  EXPECT_FALSE(sh::castPlanarImpostor(slab.tex, eye_a, eye_a + 2.0f * vec3(1.0f, 0.0f, slope), 0.0f, 2, kN, kM).hit);
  // From 1e-4 below: crosses z = 0.25 at x = -1 + 1e-4 / slope = 0.14592, i.e. t = (x + 1) / 2.
  const vec3 eye_b(-1.0f, 0.5f, 0.25f - 1e-4f);
  const sh::PlanarHit b = sh::castPlanarImpostor(slab.tex, eye_b, eye_b + 2.0f * vec3(1.0f, 0.0f, slope), 0.0f, 2, kN, kM);
  ASSERT_TRUE(b.hit);
  EXPECT_NEAR(b.t, (1e-4 / slope) / 2.0, 0.5 * kBracket + 1e-5);
  EXPECT_GE(b.point.z, 0.25f);
  // Sliding down along the top of the solid from 1e-5 inside at the same angle stays inside the
  // whole way: the hit is the box entry x = 0, t = 0.5.
  const vec3 eye_c(-1.0f, 0.5f, 0.25f + 1e-5f);
  const sh::PlanarHit c = sh::castPlanarImpostor(slab.tex, eye_c, eye_c + 2.0f * vec3(1.0f, 0.0f, -slope * 0.05f), 0.0f,
                                                 2, kN, kM);
  ASSERT_TRUE(c.hit);
  EXPECT_EQ(c.t, 0.5f);
}

TEST(RaycastHardCases, FeaturesThinnerThanOneLinearStepAreFoundExactlyWhenASampleLandsInThem) {
  // A slab [s, s + 0.05] is half a linear step (0.1) thick. Along the axis from z = 0 to 1 the
  // linear samples sit at z = k / 10: the march finds the slab if and only if one lands in it,
  // and then hits within one bracket after s.
  for (int k = 0; k < 180; ++k) {
    const float s = 0.005f * float(k) + 0.0013f;
    const UniformLayers thin(vec4(s, s + 0.05f, 1.0f, 0.0f));
    bool sample_inside = false;
    for (int i = 0; i <= kN; ++i) sample_inside |= float(i) / kN >= s && float(i) / kN <= s + 0.05f;
    const sh::PlanarHit hit = sh::castPlanarImpostor(thin.tex, vec3(0.5f, 0.5f, 0.0f), vec3(0.5f, 0.5f, 1.0f), 0.0f, 2, kN, kM);
    SCOPED_TRACE(s);
    ASSERT_EQ(hit.hit, sample_inside);
    if (hit.hit) {
      EXPECT_GE(hit.t, s);
      EXPECT_LE(hit.t, s + kBracket);
    }
  }
}

TEST(RaycastHardCases, RaysBetweenTwoLayerPairs) {
  // Solid in [0.2, 0.3] and [0.6, 0.7]; the gap (0.3, 0.6) is empty.
  const UniformLayers two(vec4(0.2f, 0.3f, 0.6f, 0.7f));
  // Level through the gap (and a shallow diagonal across it): a miss.
  EXPECT_FALSE(sh::castPlanarImpostor(two.tex, vec3(-1.0f, 0.5f, 0.45f), vec3(1.0f, 0.5f, 0.45f), 0.0f, 2, kN, kM).hit);
  EXPECT_FALSE(sh::castPlanarImpostor(two.tex, vec3(0.0f, 0.0f, 0.31f), vec3(1.0f, 1.0f, 0.59f), 0.0f, 2, kN, kM).hit);
  // From above, the first solid met is the second pair: its entry face... seen from +z that is
  // depth 0.7, the exit layer 3, at t = 0.3.
  const sh::PlanarHit down = sh::castPlanarImpostor(two.tex, vec3(0.5f, 0.5f, 1.0f), vec3(0.5f, 0.5f, 0.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(down.hit);
  EXPECT_NEAR(down.t, 0.3f, kBracket);
  EXPECT_EQ(down.layer, 3);
  // From inside the gap: down to 0.3 (layer 1, t = 0.15 / 0.45), up to 0.6 (layer 2, t = 0.15 / 0.55).
  const sh::PlanarHit to_first = sh::castPlanarImpostor(two.tex, vec3(0.5f, 0.5f, 0.45f), vec3(0.5f, 0.5f, 0.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(to_first.hit);
  EXPECT_NEAR(to_first.t, 0.15f / 0.45f, kBracket);
  EXPECT_EQ(to_first.layer, 1);
  const sh::PlanarHit to_second = sh::castPlanarImpostor(two.tex, vec3(0.5f, 0.5f, 0.45f), vec3(0.5f, 0.5f, 1.0f), 0.0f, 2, kN, kM);
  ASSERT_TRUE(to_second.hit);
  EXPECT_NEAR(to_second.t, 0.15f / 0.55f, kBracket);
  EXPECT_EQ(to_second.layer, 2);
}

TEST(RaycastHardCases, SphereTexelsHitAtTheirStoredDepth) {
  // A synthetic sphere of radius 0.4 about the box centre, sampled at texel centres of a 32^2
  // texture: at a texel centre bilinear filtering returns that texel, so an axis ray through it
  // hits at z = 0.5 - sqrt(0.16 - x^2 - y^2) (x, y from the centre), within one bracket after.
  constexpr int kR = 32;
  std::vector<vec4> texels(kR * kR, vec4(1.0f, 0.0f, 1.0f, 0.0f));
  auto centre = [](int i) { return (float(i) + 0.5f) / kR; };
  for (int j = 0; j < kR; ++j)
    for (int i = 0; i < kR; ++i) {
      const float x = centre(i) - 0.5f, y = centre(j) - 0.5f, q = 0.16f - x * x - y * y;
      if (q >= 0.0f) texels[j * kR + i] = vec4(0.5f - std::sqrt(q), 0.5f + std::sqrt(q), 1.0f, 0.0f);
    }
  const sh::LayerTexture tex{kR, kR, texels.data()};
  int hits = 0;
  for (int j = 4; j < kR - 4; ++j)
    for (int i = 4; i < kR - 4; ++i) {
      const float x = centre(i) - 0.5f, y = centre(j) - 0.5f, q = 0.16f - x * x - y * y;
      if (q < 0.02f) continue;  // near the rim a neighbour's mix decides; not this test
      const sh::PlanarHit hit = sh::castPlanarImpostor(tex, vec3(centre(i), centre(j), -1.0f),
                                                       vec3(centre(i), centre(j), 1.0f), 0.0f, 2, kN, kM);
      ASSERT_TRUE(hit.hit) << i << "," << j;
      const float z = 0.5f - std::sqrt(q);
      EXPECT_GE(hit.point.z, z - 1e-6f);
      EXPECT_LE(hit.point.z, z + kBracket + 1e-6f);
      EXPECT_EQ(hit.layer, 0);
      ++hits;
    }
  EXPECT_GT(hits, 300);
}

// ---- a real bake -----------------------------------------------------------------------------

constexpr int kSegments = 128;

class BakedSphere : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto dir = std::filesystem::temp_directory_path() / ("boxcast_hard_" + std::to_string(::getpid()));
    PlanarBakeSettings settings;
    settings.resolution = 64;
    settings.axis = 2;
    pack_ = new Pack(bakePackFromMesh(makeSphere(1.0f, kSegments), "sphere", dir / "pack", settings));
    std::filesystem::remove_all(dir);
    for (size_t t = 0; t < pack_->planar.depth.size() / 4; ++t)
      texels_.emplace_back(pack_->planar.depth[4 * t], pack_->planar.depth[4 * t + 1], pack_->planar.depth[4 * t + 2],
                           pack_->planar.depth[4 * t + 3]);
  }
  static void TearDownTestSuite() { delete pack_; }
  sh::LayerTexture tex() const { return {64, 64, texels_.data()}; }
  static Pack* pack_;
  static std::vector<vec4> texels_;
};
Pack* BakedSphere::pack_ = nullptr;
std::vector<vec4> BakedSphere::texels_;

TEST_F(BakedSphere, AxisRaysThroughTexelCentresHitTheAnalyticSphere) {
  // Unit sphere, 128 segments: inscribed facets lie within 1 - cos(2 pi / 128) = 1.2e-3 of it
  // radially, i.e. 1.2e-3 / n_z along the axis where the normal's axis component is n_z = |z|.
  const Box& box = pack_->manifest.box;
  const vec3 size = box.size();
  int tested = 0;
  for (int j = 8; j < 56; j += 3)
    for (int i = 8; i < 56; i += 3) {
      const float u = (float(i) + 0.5f) / 64.0f, v = (float(j) + 0.5f) / 64.0f;
      const double x = box.min.x + u * size.x, y = box.min.y + v * size.y, q = 1.0 - x * x - y * y;
      if (q < 0.05) continue;
      const double tolerance = 1.2e-3 / std::sqrt(q) + kBracket * size.z * 1.5 + 2e-4;  // + half a depth ulp
      const sh::PlanarHit hit = sh::castPlanarImpostor(tex(), vec3(u, v, -0.5f), vec3(u, v, 1.0f), 0.0f, 2, kN, kM);
      ASSERT_TRUE(hit.hit);
      EXPECT_NEAR(box.min.z + hit.point.z * size.z, -std::sqrt(q), tolerance) << i << "," << j;
      ++tested;
    }
  EXPECT_GT(tested, 100);
}

TEST_F(BakedSphere, CameraInsideTheBoxSeesTheSphereOrTheNearPlaneCap) {
  const Box& box = pack_->manifest.box;
  // At the box corner region (outside the sphere), looking at the centre: the analytic hit is at
  // distance |eye| - 1 along the ray.
  const vec3 eye_model = box.min * 0.98f;  // inside the box, |eye| = 0.98 sqrt(3) (1 + pad)
  const vec3 eye = box.toUnit(eye_model);
  const vec3 d = box.toUnit(glm::vec3(0.0f)) - eye;
  const float t_exit = sh::boxExitT(eye, d);
  const sh::PlanarHit hit = sh::castPlanarImpostor(tex(), eye, eye + t_exit * d, 0.0f, 2, kN, kM);
  ASSERT_TRUE(hit.hit);
  const double expected = (glm::length(eye_model) - 1.0) / glm::length(eye_model);  // fraction of eye->centre
  EXPECT_NEAR(hit.t * t_exit, expected, 0.01);
  // At the centre, inside the solid: every direction hits at once (t = 0) or at the near plane.
  for (const vec3& dir : {vec3(1, 0, 0), vec3(0, 0, -1), vec3(0.3f, -0.5f, 0.8f)}) {
    const vec3 c = box.toUnit(vec3(0.0f)), dd = dir / box.size();
    const float t_out = sh::boxExitT(c, dd);
    EXPECT_EQ(sh::castPlanarImpostor(tex(), c, c + t_out * dd, 0.0f, 2, kN, kM).t, 0.0f);
    const sh::PlanarHit cap = sh::castPlanarImpostor(tex(), c, c + t_out * dd, 0.3f, 2, kN, kM);
    EXPECT_TRUE(cap.hit);
    EXPECT_EQ(cap.t, 0.3f);
  }
}

// Baked along z at 64^2, the rays of texels (31,32) and (32,32) of a 192-segment sphere pass
// exactly along the edges of the pole fan (phi = 45 and 135 degrees = 24 and 72 segments). The
// baker once lost those intervals (holes at both poles); it now merges coincident hits.
TEST(BakedSpherePoleFan, RaysAlongPoleFanEdgesKeepTheirInterval) {
  PlanarBakeSettings settings;
  settings.resolution = 64;
  settings.axis = 2;
  const PlanarBakeResult bake = bakePlanar(makeSphere(1.0f, 192), settings);
  for (const int i : {31, 32}) {
    const size_t at = bake.layers.index(i, 32, 0);
    EXPECT_LT(bake.layers.depth[at], bake.layers.depth[at + 1]) << "texel " << i << ",32 lost its interval";
  }
  EXPECT_EQ(bake.lost_surface_fraction, 0.0);
}

// ---- world to box: very small, very large and very thin boxes ---------------------------------

struct WorldCase {
  vec3 box_min, box_size;  // model units
  float scale;              // uniform instance scale
  int axis;                 // the slab's axis
};

TEST(RaycastHardCases, SmallLargeAndThinBoxesThroughWorldToBox) {
  // A slab filling the middle half of the box along `axis` (layers (0.25, 0.75)). An instance at a
  // few box sizes from the origin, rotated 30 degrees about (1, 2, 3); the eye 4 box diagonals away
  // looks at the box centre. Analytic answer (double): the entry t of the sub-box that is solid.
  const WorldCase cases[] = {
      {vec3(-0.5e-4f), vec3(1e-4f), 1.0f, 2},      {vec3(-0.5f), vec3(1.0f), 1.0f, 0},
      {vec3(-0.5e5f), vec3(1e5f), 1.0f, 1},        {vec3(0.0f), vec3(1.0f, 1.0f, 1e-3f), 1.0f, 2},
      {vec3(0.0f), vec3(1.0f, 1.0f, 1e-3f), 1.0f, 0}, {vec3(-2.0f), vec3(4.0f, 4e-3f, 4.0f), 2.5e4f, 1},
      {vec3(-2.0f), vec3(4.0f), 2.5e-5f, 2},
  };
  const UniformLayers slab(kSlab);
  const vec4 rotation = [] {
    const glm::quat q = glm::angleAxis(glm::radians(30.0f), glm::normalize(vec3(1, 2, 3)));
    return vec4(q.x, q.y, q.z, q.w);
  }();
  int index = 0;
  for (const WorldCase& wc : cases) {
    SCOPED_TRACE(index++);
    const vec3 extent = wc.box_size * wc.scale;
    const float diag = glm::length(extent);
    const vec3 position = vec3(3.0f * diag, -2.0f * diag, diag);
    const vec3 centre_model = wc.box_min + 0.5f * wc.box_size;
    const vec3 centre_world = position + sh::rotateByQuat(rotation, wc.scale * centre_model);
    for (const vec3& from : {vec3(0.2f, 0.9f, 0.4f), vec3(-0.7f, 0.1f, -0.7f), vec3(0.0f, 0.0f, 1.0f)}) {
      const vec3 eye_world = centre_world + 4.0f * diag * glm::normalize(from);
      const vec3 eye = sh::worldToBox(eye_world, position, rotation, vec3(wc.scale), wc.box_min, wc.box_size);
      const vec3 c = sh::worldToBox(centre_world, position, rotation, vec3(wc.scale), wc.box_min, wc.box_size);
      const vec3 d = c - eye;
      const float t_exit = sh::boxExitT(eye, d);
      const vec3 back = eye + t_exit * d;
      const sh::PlanarHit hit = sh::castPlanarImpostor(slab.tex, eye, back, 0.0f, wc.axis, kN, kM);
      ASSERT_TRUE(hit.hit);
      // Analytic, in double box coordinates: the sub-box with [0.25, 0.75] along the axis.
      const glm::dvec3 o(eye), dd(d);
      double t_in = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double lo = k == wc.axis ? 0.25 : 0.0, hi = k == wc.axis ? 0.75 : 1.0;
        if (dd[k] != 0.0) t_in = std::max(t_in, std::min((lo - o[k]) / dd[k], (hi - o[k]) / dd[k]));
      }
      const double t_box = std::max(0.0, double(sh::boxEntryT(eye, d)));
      // One bracket of the marched part, plus float rounding of the eye far from the box.
      const double tolerance = (t_exit - t_box) * kBracket + 1e-5 * t_exit;
      EXPECT_NEAR(double(hit.t) * t_exit, t_in, tolerance);
      EXPECT_TRUE(std::isfinite(hit.t));
    }
  }
}

}  // namespace
}  // namespace boxcast
