// The asteroid-ring scene: the procedural asteroid mesh and the orbit simulation.
#include <gtest/gtest.h>

#include "mesh_checks.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "demo_scenes/asteroid.h"
#include "demo_scenes/asteroid_ring.h"

namespace boxcast {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;


TEST(Asteroid, IsClosedAndConsistentlyWound) {
  for (int subdivisions : {0, 2, 4}) {
    const TriangleMesh mesh = makeAsteroid(3, subdivisions);
    const size_t faces = 20u << (2 * subdivisions);
    ASSERT_EQ(mesh.triangles.size(), faces);
    EXPECT_EQ(mesh.positions.size(), faces / 2 + 2);  // Euler: V - E + F = 2, E = 3F/2
    EXPECT_EQ(mesh.corner_normals.size(), 3 * faces);
    test::expectClosedAndOutward(mesh);
  }
}

TEST(Asteroid, StaysWithinItsDisplacementBoundsAndFacesOutward) {
  const TriangleMesh mesh = makeAsteroid(11, 4);
  float smallest = 1e9f, largest = 0.0f;
  for (const glm::vec3& p : mesh.positions) {
    smallest = std::min(smallest, glm::length(p));
    largest = std::max(largest, glm::length(p));
  }
  EXPECT_GE(smallest, 0.65f);
  EXPECT_LE(largest, 1.35f);
  EXPECT_GT(largest - smallest, 0.1f);  // it is rocky, not a sphere
  // Star-shaped about the origin: every face sees the origin behind it.
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    ASSERT_GT(glm::dot(glm::cross(b - a, c - a), a), 0.0f);
  }
  // Corner normals point outward.
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = mesh.positions[mesh.triangles[t][k]];
      ASSERT_GT(glm::dot(mesh.corner_normals[3 * t + k], p), 0.0f) << "triangle " << t;
    }
  }
}

TEST(Asteroid, IsDeterministicPerSeedAndDiffersAcrossSeeds) {
  const TriangleMesh a = makeAsteroid(5, 3), b = makeAsteroid(5, 3), c = makeAsteroid(6, 3);
  ASSERT_EQ(a.positions.size(), c.positions.size());
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, c.triangles);  // same topology
  float difference = 0.0f;
  for (size_t i = 0; i < a.positions.size(); ++i) {
    difference = std::max(difference, glm::length(a.positions[i] - c.positions[i]));
  }
  EXPECT_GT(difference, 0.05f);
}

TEST(AsteroidRing, PositionsLieInTheRing) {
  AsteroidRingSettings settings;
  settings.count = 5000;
  AsteroidRing ring(settings);
  for (double time : {0.0, 37.5, 1234.0}) {
    ring.update(time);
    ASSERT_EQ(ring.instances().size(), settings.count);
    uint32_t middle_half = 0;
    for (const shader::InstanceData& instance : ring.instances()) {
      const glm::vec3 p(instance.position_phase);
      const float r = glm::length(p);
      ASSERT_GE(r, settings.inner_radius * 0.9999f);
      ASSERT_LE(r, settings.outer_radius * 1.0001f);
      ASSERT_LE(std::abs(p.y), 0.5f * settings.thickness + 1e-4f);
      if (std::abs(r - 23.0f) < 3.5f) ++middle_half;
      const glm::vec3 scale(instance.scale_pack);
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(scale[k], 0.7f * settings.min_scale - 1e-6f);
        ASSERT_LE(scale[k], 1.3f * settings.max_scale + 1e-6f);
      }
      const float pack = instance.scale_pack.w;
      ASSERT_TRUE(pack == 0.0f || pack == 1.0f || pack == 2.0f) << pack;
      ASSERT_NEAR(glm::length(glm::vec4(instance.rotation)), 1.0f, 1e-5f);
    }
    // Denser towards the middle: the middle half of the radii holds 3/4 of a triangular density.
    EXPECT_GT(middle_half, settings.count * 0.7);
  }
}

TEST(AsteroidRing, OrbitFollowsKeplerAnalytically) {
  AsteroidRingSettings settings;
  settings.count = 200;
  settings.thickness = 0.0f;  // flat: the orbit angle is the angle in the x-z plane
  AsteroidRing ring(settings);
  const std::vector<shader::InstanceData> start(ring.instances().begin(), ring.instances().end());
  for (double time : {10.0, 500.0, 1e6}) {
    ring.update(time);
    for (size_t i = 0; i < start.size(); ++i) {
      const glm::dvec3 p0(start[i].position_phase), p(ring.instances()[i].position_phase);
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
      const double r = glm::length(p0);
      ASSERT_NEAR(glm::length(p), r, 1e-4 * r) << "t = " << time;
      ASSERT_NEAR(p.y, 0.0, 1e-6);
      // Counter-clockwise seen from +y, at sqrt(GM / r^3) rad/s.
      const double travelled = std::atan2(-p.z, p.x) - std::atan2(-p0.z, p0.x);
      const double expected = std::sqrt(AsteroidRing::kGravitationalParameter / (r * r * r)) * time;
      // The radius comes back through float, so the expected angle carries its relative error.
      const double tolerance = 2e-4 + 1.5 * 1e-7 * expected;
      ASSERT_NEAR(std::remainder(travelled - expected, kTwoPi), 0.0, tolerance)
          << "asteroid " << i << ", t = " << time;
    }
  }
}

TEST(AsteroidRing, InclinedOrbitsStayCircularAtLargeTimes) {
  AsteroidRing ring(AsteroidRingSettings{});
  const std::vector<shader::InstanceData> start(ring.instances().begin(), ring.instances().end());
  ring.update(1e6);
  for (size_t i = 0; i < start.size(); ++i) {
    const glm::vec3 p0(start[i].position_phase), p(ring.instances()[i].position_phase);
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    ASSERT_NEAR(glm::length(p), glm::length(p0), 1e-4f * glm::length(p0));
    ASSERT_TRUE(std::isfinite(ring.instances()[i].rotation.w));
    EXPECT_EQ(start[i].scale_pack, ring.instances()[i].scale_pack);
    EXPECT_EQ(start[i].position_phase.w, ring.instances()[i].position_phase.w);
  }
}

TEST(AsteroidRing, InnerOrbitsOvertakeOuterOnesAsKeplerSays) {
  // Kepler's third law without GM: the ratio of angular speeds is (r_outer / r_inner)^1.5.
  EXPECT_NEAR(AsteroidRing::angularSpeed(16.0) / AsteroidRing::angularSpeed(30.0),
              std::pow(30.0 / 16.0, 1.5), 1e-12);
}

TEST(AsteroidRing, IsDeterministicPerSeed) {
  AsteroidRingSettings settings;
  settings.count = 300;
  AsteroidRing a(settings), b(settings);
  settings.seed = 2;
  AsteroidRing c(settings);
  a.update(12.0);
  b.update(12.0);
  c.update(12.0);
  for (size_t i = 0; i < a.instances().size(); ++i) {
    ASSERT_EQ(a.instances()[i].position_phase, b.instances()[i].position_phase);
    ASSERT_EQ(a.instances()[i].rotation, b.instances()[i].rotation);
  }
  EXPECT_NE(a.instances()[0].position_phase, c.instances()[0].position_phase);
}

// Shared out over workers (enough orbits for several), the update is the one worker's.
TEST(AsteroidRing, TheSameWhateverTheWorkerCount) {
  AsteroidRingSettings settings;
  settings.count = 70000;
  settings.threads = 1;
  AsteroidRing one(settings);
  settings.threads = 4;
  AsteroidRing many(settings);
  for (double time : {0.0, 41.25}) {
    one.update(time);
    many.update(time);
    for (size_t i = 0; i < one.instances().size(); ++i) {
      ASSERT_EQ(one.instances()[i].position_phase, many.instances()[i].position_phase) << i;
      ASSERT_EQ(one.instances()[i].rotation, many.instances()[i].rotation) << i;
    }
  }
}

}  // namespace
}  // namespace boxcast
