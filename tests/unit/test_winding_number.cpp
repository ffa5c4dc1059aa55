// The generalized winding number (baker/winding_number.h) against analytic answers, and the open
// mesh bake that uses it as its inside rule (ray_scene.h, intervalsByWindingNumber).
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "baker/planar_bake.h"
#include "baker/winding_number.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {

// The cube of side 2 about the origin without its top face (z = +1): open, 4 boundary edges.
TriangleMesh openBox() {
  TriangleMesh mesh = makeCube(2.0f);
  TriangleMesh open;
  open.positions = mesh.positions;
  for (const glm::uvec3& t : mesh.triangles)
    if (!(mesh.positions[t.x].z > 0.99f && mesh.positions[t.y].z > 0.99f && mesh.positions[t.z].z > 0.99f))
      open.triangles.push_back(t);
  computeCornerNormals(open);
  return open;
}

// Exact: every triangle's solid angle, no tree.
double exactWinding(const TriangleMesh& mesh, glm::dvec3 p) {
  double w = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = glm::dvec3(mesh.positions[t.x]) - p, b = glm::dvec3(mesh.positions[t.y]) - p,
                     c = glm::dvec3(mesh.positions[t.z]) - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    w += 2.0 * std::atan2(glm::dot(a, glm::cross(b, c)),
                          la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb);
  }
  return w / (4.0 * std::numbers::pi);
}

TEST(WindingNumber, IsOneInsideAndZeroOutsideAClosedMesh) {
  const TriangleMesh sphere = makeSphere(1.0f, 48);
  const WindingNumber w(sphere);
  // First-order dipoles 2 radii out: within a few hundredths (measured 0.024 at the centre).
  EXPECT_NEAR(w.at(glm::vec3(0.0f)), 1.0f, 0.03f);
  EXPECT_NEAR(w.at(glm::vec3(0.3f, -0.5f, 0.2f)), 1.0f, 0.01f);
  EXPECT_NEAR(w.at(glm::vec3(3.0f, 0.0f, 0.0f)), 0.0f, 0.005f);
  EXPECT_NEAR(w.at(glm::vec3(0.0f, 1.2f, 0.1f)), 0.0f, 0.005f);
}

TEST(WindingNumber, TheTreeAgreesWithTheExactSumEverywhere) {
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 64, 32);
  const WindingNumber w(torus);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const glm::vec3 p(u(rng), u(rng), 0.5f * u(rng));
    worst = std::max(worst, std::abs(double(w.at(p)) - exactWinding(torus, glm::dvec3(p))));
  }
  // Measured 0.069 (first order, 2 radii; 0.023 at 3, 0.0095 at 4): far from the 1/2 that decides.
  EXPECT_LT(worst, 0.08);
}

TEST(WindingNumber, AnOpenBoxHoldsItsInsideByItsSolidAngle) {
  const TriangleMesh box = openBox();
  const WindingNumber w(box);
  // From the centre, the 5 faces left subtend 5/6 of the sphere.
  EXPECT_NEAR(w.at(glm::vec3(0.0f)), 5.0f / 6.0f, 1e-3f);
  EXPECT_GT(w.at(glm::vec3(0.0f, 0.0f, -0.9f)), 0.5f);  // near the bottom: inside
  EXPECT_LT(w.at(glm::vec3(0.0f, 0.0f, 1.5f)), 0.5f);   // above the opening: outside
  EXPECT_NEAR(w.at(glm::vec3(0.0f, 0.0f, 5.0f)), 0.0f, 0.02f);
}

TEST(WindingNumber, AnOpenBoxBakesAClosedVolumeWithACapOverItsHole) {
  // Rays along +z enter through the bottom and leave through the missing top: crossing parity
  // leaves each one open (all its surface lost); the winding number closes it where w = 1/2, near
  // the opening's plane.
  PlanarBakeSettings settings;
  settings.resolution = 32;
  settings.axis = 2;
  const PlanarBakeResult bake = bakePlanar(openBox(), settings);
  EXPECT_EQ(bake.lost_surface_fraction, 0.0);
  const PlanarLayers& l = bake.layers;
  const float top = (1.0f - bake.box.min.z) / bake.box.size().z;  // z = +1 in box depth
  const float bottom = (-1.0f - bake.box.min.z) / bake.box.size().z;
  for (int i : {8, 16, 24})
    for (int j : {8, 16, 24}) {
      SCOPED_TRACE(testing::Message() << "texel " << i << ", " << j);
      // One interval, bottom to the cap: in whichever slot the bake matched it to.
      int intervals = 0;
      for (int k = 0; k < l.layer_count / 2; ++k) {
        const float entry = l.depth[l.index(i, j, 2 * k)], exit = l.depth[l.index(i, j, 2 * k + 1)];
        if (entry > exit) continue;
        ++intervals;
        EXPECT_NEAR(entry, bottom, 1e-3f);
        EXPECT_NEAR(exit, top, 0.05f) << "the cap sits near the opening";
        EXPECT_LT(exit, top + 0.1f);
      }
      EXPECT_EQ(intervals, 1);
    }
}

}  // namespace
}  // namespace boxcast
