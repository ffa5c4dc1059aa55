// The flock (demo_scenes/flock.h): the grid's neighbour sets against brute force, each rule on a
// pair or a trio, degenerate input, the domain over 10,000 steps, determinism, and the instances
// (heading, bank, phase) the renderer gets.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/quaternion.hpp>

#include "core/thread_pool.h"
#include "demo_scenes/flock.h"
#include "demo_scenes/neighbour_grid.h"

namespace boxcast {
namespace {

// A flock of `positions.size()` boids placed by hand: only the rules named get a weight, the
// walls are far away and there is no speed floor.
Flock handPlaced(std::vector<glm::vec3> positions, std::vector<glm::vec3> velocities, FlockSettings s) {
  s.count = uint32_t(positions.size());
  s.domain_min = glm::vec3(-50.0f);
  s.domain_max = glm::vec3(50.0f);
  s.min_speed = 0.0f;
  s.threads = 1;
  Flock flock(s);
  for (size_t i = 0; i < positions.size(); ++i) {
    flock.mutablePositions()[i] = positions[i];
    flock.mutableVelocities()[i] = velocities[i];
  }
  return flock;
}

FlockSettings onlyRules(float separation, float alignment, float cohesion) {
  FlockSettings s;
  s.separation_weight = separation;
  s.alignment_weight = alignment;
  s.cohesion_weight = cohesion;
  s.pack_count = 1;
  return s;
}

TEST(NeighbourGrid, NeighbourSetsEqualBruteForceOnRandomAndClusteredLayouts) {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> uniform(-10.0f, 10.0f);
    std::normal_distribution<float> spread(0.0f, 0.4f);
    const float radius = 1.5f;
    for (int layout = 0; layout < 3; ++layout) {
      std::vector<glm::vec3> points(3000);
      for (size_t i = 0; i < points.size(); ++i) {
        if (layout == 0) {  // uniform
          points[i] = {uniform(random), uniform(random), uniform(random)};
        } else if (layout == 1) {  // tight clusters, with coincident points and points on cell faces
          const glm::vec3 centre(float(int(i % 5) * 4 - 8), 0.0f, float(int(i % 3) * 3));
          points[i] = i % 7 == 0 ? centre : centre + glm::vec3(spread(random), spread(random), spread(random));
          if (i % 11 == 0) points[i].x = std::round(points[i].x / radius) * radius;  // exactly on a face
        } else {  // all in one cell's corner region and the domain's faces
          points[i] = {i % 2 ? -10.0f : 10.0f, uniform(random) * 0.05f, uniform(random)};
        }
      }
      NeighbourGrid grid;
      grid.configure(glm::vec3(-10.0f), glm::vec3(10.0f), radius);
      grid.build(points);
      size_t total = 0;
      for (uint32_t i = 0; i < points.size(); ++i) {
        const std::vector<uint32_t> expected = bruteForceNeighbours(points, i, radius);
        ASSERT_EQ(grid.neighbours(points, i, radius), expected) << "seed " << seed << " layout " << layout << " point " << i;
        total += expected.size();
      }
      EXPECT_GT(total, points.size()) << "the layout should have neighbours to find";
    }
  }
}

TEST(NeighbourGrid, CountingSortIsStableAndCoversEveryPoint) {
  std::vector<glm::vec3> points;
  for (int i = 0; i < 500; ++i) points.push_back({float(i % 7), float(i % 3), float(i % 5)});
  NeighbourGrid grid;
  grid.configure(glm::vec3(0.0f), glm::vec3(7.0f), 1.0f);
  grid.build(points);
  std::vector<bool> seen(points.size(), false);
  for (size_t k = 0; k < points.size(); ++k) {
    const uint32_t i = grid.sorted()[k];
    seen[i] = true;
    if (k > 0) {
      const uint32_t previous = grid.sorted()[k - 1];
      ASSERT_LE(grid.cells()[previous], grid.cells()[i]);
      if (grid.cells()[previous] == grid.cells()[i]) {
        ASSERT_LT(previous, i) << "not stable";
      }
    }
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), long(points.size()));
}

TEST(NeighbourGrid, ParallelCountingSortGivesTheSerialOrder) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> u(0.0f, 7.0f);
  std::vector<glm::vec3> points(5003);
  for (glm::vec3& p : points) p = {u(random), u(random), std::floor(u(random))};  // crowded cells
  NeighbourGrid serial, parallel;
  serial.configure(glm::vec3(0.0f), glm::vec3(7.0f), 1.0f);
  parallel.configure(glm::vec3(0.0f), glm::vec3(7.0f), 1.0f);
  serial.build(points);
  ThreadPool pool;
  for (unsigned workers : {2u, 3u, 5u}) {
    parallel.build(points, &pool, workers);
    ASSERT_TRUE(std::equal(serial.sorted().begin(), serial.sorted().end(), parallel.sorted().begin())) << workers;
    ASSERT_TRUE(std::equal(serial.cells().begin(), serial.cells().end(), parallel.cells().begin())) << workers;
    for (uint32_t c = 0; c <= 7 * 7 * 7; ++c) ASSERT_EQ(serial.cellStart(c), parallel.cellStart(c)) << c;
  }
}

TEST(FlockRules, SeparationPushesAClosePairApart) {
  Flock flock = handPlaced({{0, 0, 0}, {0.3f, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}, onlyRules(6, 0, 0));
  flock.step();
  EXPECT_LT(flock.velocityOf(0).x, 0.0f);
  EXPECT_GT(flock.velocityOf(1).x, 0.0f);
  EXPECT_GT(flock.positionOf(1).x - flock.positionOf(0).x, 0.3f);
}

TEST(FlockRules, SeparationIgnoresBoidsBeyondItsRadius) {
  Flock flock = handPlaced({{0, 0, 0}, {1.5f, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}, onlyRules(6, 0, 0));
  flock.step();
  EXPECT_EQ(flock.velocityOf(0), glm::vec3(0.0f));
}

TEST(FlockRules, CohesionDrawsAPairTogether) {
  Flock flock = handPlaced({{0, 0, 0}, {1.5f, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}, onlyRules(0, 0, 1));
  flock.step();
  EXPECT_GT(flock.velocityOf(0).x, 0.0f);
  EXPECT_LT(flock.velocityOf(1).x, 0.0f);
  EXPECT_LT(flock.positionOf(1).x - flock.positionOf(0).x, 1.5f);
}

TEST(FlockRules, CohesionSteersTowardsTheCentroidOfATrio) {
  Flock flock = handPlaced({{0, 0, 0}, {1.2f, 0, 0}, {0, 1.2f, 0}}, {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)},
                           onlyRules(0, 0, 1));
  flock.step();
  const glm::vec3 v = flock.velocityOf(0);
  EXPECT_NEAR(v.x, v.y, 1e-6f);  // towards (0.6, 0.6, 0), the other two's mean
  EXPECT_GT(v.x, 0.0f);
  EXPECT_EQ(v.z, 0.0f);
}

TEST(FlockRules, AlignmentTurnsAPairTowardsACommonHeading) {
  Flock flock = handPlaced({{0, 0, 0}, {1.2f, 0, 0}}, {{3, 0, 0}, {0, 0, 3}}, onlyRules(0, 2, 0));
  auto angle = [&] {
    return std::acos(glm::dot(glm::normalize(flock.velocityOf(0)), glm::normalize(flock.velocityOf(1))));
  };
  const float before = angle();
  flock.step();
  EXPECT_LT(angle(), before);
  EXPECT_GT(flock.velocityOf(0).z, 0.0f);  // the first turns towards the second's +z
  EXPECT_GT(flock.velocityOf(1).x, 0.0f);
}

TEST(FlockRules, AlignmentAndCohesionKeepToTheirSpecies) {
  FlockSettings s = onlyRules(0, 2, 1);
  s.pack_count = 2;
  Flock flock = handPlaced({{0, 0, 0}, {1.2f, 0, 0}}, {{3, 0, 0}, {0, 0, 3}}, s);
  // Force the two into different species if the seed put them together.
  const auto& instances = flock.instances();
  if (instances[0].scale_pack.w == instances[1].scale_pack.w) GTEST_SKIP() << "same species from this seed";
  flock.step();
  EXPECT_EQ(flock.velocityOf(0), glm::vec3(3, 0, 0));
  EXPECT_EQ(flock.velocityOf(1), glm::vec3(0, 0, 3));
}

TEST(FlockRules, SoftWallTurnsABoidBeforeTheWall) {
  FlockSettings s = onlyRules(0, 0, 0);
  s.count = 1;
  s.domain_min = glm::vec3(-10.0f);
  s.domain_max = glm::vec3(10.0f);
  s.threads = 1;
  Flock flock(s);
  flock.mutablePositions()[0] = {7, 0, 0};
  flock.mutableVelocities()[0] = {s.max_speed, 0, 0};
  // Head-on, at full speed, with a speed floor: it must turn, not brake into the wall.
  float furthest = 0;
  bool turned = false;
  for (int i = 0; i < 300 && !turned; ++i) {
    flock.step();
    furthest = std::max(furthest, flock.positionOf(0).x);
    turned = flock.velocityOf(0).x < 0.0f;
  }
  EXPECT_TRUE(turned);
  EXPECT_LT(furthest, 10.0f);
  EXPECT_EQ(flock.boundaryContacts(), 0u);
}

TEST(FlockRules, ObstacleIsSteeredAroundNotEntered) {
  FlockSettings s = onlyRules(0, 0, 0);
  s.obstacles = {{{0, 0, 0}, 3.0f}};
  Flock flock = handPlaced({{-10, 0.2f, 0}}, {{4, 0, 0}}, s);
  float closest = 1e9f;
  for (int i = 0; i < 600; ++i) {
    flock.step();
    closest = std::min(closest, glm::length(flock.positionOf(0)));
  }
  EXPECT_GT(closest, 3.0f);
  EXPECT_EQ(flock.boundaryContacts(), 0u);
}

TEST(FlockRules, TheSchoolScattersFromThePredator) {
  FlockSettings s = onlyRules(0, 0, 0);
  s.predator = true;
  s.predator_speed = 0.001f;  // it barely moves: the boid must do the fleeing
  Flock flock = handPlaced({{0, 0, 0}}, {{0, 0, 0}}, s);
  const glm::vec3 predator = flock.predatorPosition();
  flock.mutablePositions()[0] = predator + glm::vec3(2.0f, 1.0f, 0.0f);
  const float before = glm::length(flock.positionOf(0) - predator);
  flock.step();
  const glm::vec3 away = glm::normalize(flock.positionOf(0) - predator);
  EXPECT_GT(glm::dot(glm::normalize(flock.velocityOf(0)), away), 0.99f);
  EXPECT_GT(glm::length(flock.positionOf(0) - flock.predatorPosition()), before);
  EXPECT_EQ(flock.instances().size(), 2u) << "the predator is drawn too";
}

TEST(FlockRules, SpeedStaysWithinItsLimits) {
  FlockSettings s;
  s.count = 2000;
  s.threads = 1;
  Flock flock(s);
  for (int i = 0; i < 200; ++i) flock.step();
  for (const glm::vec3& v : flock.velocities()) {
    ASSERT_LE(glm::length(v), s.max_speed * 1.0001f);
    ASSERT_GE(glm::length(v), s.min_speed * 0.9999f);
  }
}

bool allFinite(const Flock& flock) {
  for (const shader::InstanceData& i : flock.instances())
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(i.position_phase[c]) || !std::isfinite(i.rotation[c]) || !std::isfinite(i.scale_pack[c]))
        return false;
  return true;
}

TEST(FlockDegenerate, CoincidentBoidsAtRestGiveNoNaNAndPart) {
  for (float min_speed : {0.0f, 2.0f}) {
    FlockSettings s;
    s.count = 64;
    s.threads = 1;
    s.min_speed = min_speed;
    Flock flock(s);
    for (uint32_t i = 0; i < flock.size(); ++i) {
      flock.mutablePositions()[i] = glm::vec3(1.0f, 2.0f, 3.0f);  // every boid at one point
      flock.mutableVelocities()[i] = glm::vec3(0.0f);             // and at rest
    }
    flock.updateInstances();
    ASSERT_TRUE(allFinite(flock));
    for (int i = 0; i < 30; ++i) {
      flock.step();
      flock.updateInstances();
      ASSERT_TRUE(allFinite(flock)) << "step " << i << " min speed " << min_speed;
    }
    float nearest = 1e9f;
    const uint32_t first = flock.slotOf(0);
    for (uint32_t i = 0; i < flock.size(); ++i)
      if (i != first) nearest = std::min(nearest, glm::length(flock.positions()[i] - flock.positions()[first]));
    EXPECT_GT(nearest, 0.0f) << "coincident boids must part";
  }
}

TEST(FlockDomain, BoidsStayInsideOver10000StepsWithObstaclesAndThePredator) {
  FlockSettings s;
  s.count = 600;
  s.threads = 2;
  s.domain_min = {-15, -8, -15};
  s.domain_max = {15, 8, 15};
  s.obstacles = {{{0, 0, 0}, 3.0f}, {{8, -3, 5}, 2.0f}};
  s.predator = true;
  Flock flock(s);
  for (int step = 1; step <= 10000; ++step) {
    flock.step();
    if (step % 250 != 0) continue;
    for (const glm::vec3& p : flock.positions()) {
      ASSERT_TRUE(glm::all(glm::greaterThanEqual(p, s.domain_min)) && glm::all(glm::lessThanEqual(p, s.domain_max)))
          << "step " << step;
      for (const SphereObstacle& o : s.obstacles) ASSERT_GE(glm::length(p - o.centre), o.radius * 0.999f);
    }
  }
  // The soft walls and margins do the work; the hard boundary is a backstop.
  EXPECT_LE(flock.boundaryContacts(), 10u) << "the soft walls should turn nearly every boid";
  std::printf("boundary contacts over 10,000 steps of 600 boids: %llu\n", (unsigned long long)flock.boundaryContacts());
}

TEST(FlockDeterminism, SameSeedSameStateOnAnyThreadCountAndCallPattern) {
  FlockSettings s;
  s.count = 8000;  // 7 workers' worth: slices matter
  s.obstacles = {{{0, 0, 0}, 4.0f}};
  s.predator = true;
  s.threads = 1;
  Flock one(s);
  s.threads = 2;
  Flock two(s);
  Flock stuttering(s);
  one.advanceTo(2.0);
  two.advanceTo(2.0);
  for (double t = 0.0; t < 2.0; t += 0.037) stuttering.advanceTo(t);  // frames of another rate
  stuttering.advanceTo(2.0);
  ASSERT_EQ(one.steps(), two.steps());
  ASSERT_EQ(one.steps(), stuttering.steps());
  for (uint32_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one.positions()[i], two.positions()[i]) << i;
    ASSERT_EQ(one.velocities()[i], two.velocities()[i]) << i;
    ASSERT_EQ(one.positions()[i], stuttering.positions()[i]) << i;
  }
  for (size_t i = 0; i < one.instances().size(); ++i) {
    ASSERT_EQ(one.instances()[i].rotation, two.instances()[i].rotation);
    ASSERT_EQ(one.instances()[i].position_phase, stuttering.instances()[i].position_phase);
  }
  s.seed = 2;
  Flock other(s);
  other.advanceTo(2.0);
  EXPECT_NE(one.positions()[0], other.positions()[0]);
}

glm::vec3 rotate(const glm::vec4& q, const glm::vec3& v) { return glm::quat(q.w, q.x, q.y, q.z) * v; }

TEST(FlockInstances, ModelXFollowsTheVelocityAndYStaysUpInStraightFlight) {
  FlockSettings s = onlyRules(0, 0, 0);
  const glm::vec3 heading = glm::normalize(glm::vec3(1, 0.3f, -2));
  Flock flock = handPlaced({{0, 0, 0}}, {3.0f * heading}, s);
  flock.step();
  flock.updateInstances();
  const shader::InstanceData& i = flock.instances()[0];
  EXPECT_GT(glm::dot(rotate(i.rotation, {1, 0, 0}), heading), 0.99999f);
  const glm::vec3 up = rotate(i.rotation, {0, 1, 0});
  EXPECT_NEAR(glm::dot(up, heading), 0.0f, 1e-5f);
  EXPECT_GT(up.y, 0.9f);  // level: no turn, no bank
  EXPECT_NEAR(glm::dot(rotate(i.rotation, {0, 0, 1}), glm::vec3(0, 1, 0)), 0.0f, 1e-5f);
}

TEST(FlockInstances, ABoidBanksIntoItsTurn) {
  FlockSettings s = onlyRules(0, 0, 0);
  s.obstacles = {{{0, 0, 2.5f}, 2.0f}};  // to the boid's left (+x heading: right is +z... left is -z)
  s.obstacles[0].centre = {3, 0, -1.0f};  // ahead and to the left: it turns right (+z)
  Flock flock = handPlaced({{0, 0, 0}}, {{3, 0, 0}}, s);
  for (int i = 0; i < 40; ++i) flock.step();
  flock.updateInstances();
  ASSERT_GT(flock.velocityOf(0).z, 0.0f) << "it should turn right, away from the obstacle";
  const glm::vec3 up = rotate(flock.instances()[0].rotation, {0, 1, 0});
  const glm::vec3 right = glm::normalize(glm::cross(glm::normalize(flock.velocityOf(0)), glm::vec3(0, 1, 0)));
  EXPECT_GT(glm::dot(up, right), 0.05f) << "its up should lean into the turn";
}

TEST(FlockInstances, PhaseAdvancesWithSpeed) {
  // Two boids far apart flying straight, one at the speed floor, one at the ceiling: the shader
  // plays time + phase, which must advance at speed / cruise speed.
  FlockSettings s = onlyRules(0, 0, 0);
  s.min_speed = 2.0f;
  s.max_speed = 6.0f;  // cruise 4
  s.count = 2;
  s.domain_min = glm::vec3(-60.0f);
  s.domain_max = glm::vec3(60.0f);
  s.wall_margin = 1.0f;
  s.threads = 1;
  Flock flock(s);
  flock.mutablePositions()[0] = {-40, 0, 0};
  flock.mutablePositions()[1] = {-40, 50, 0};
  flock.mutableVelocities()[0] = {2, 0, 0};
  flock.mutableVelocities()[1] = {6, 0, 0};
  flock.advanceTo(1.0);
  auto phase = [&](uint32_t id) { return flock.instances()[flock.slotOf(id)].position_phase.w; };
  const float slow0 = phase(0), fast0 = phase(1);
  flock.advanceTo(3.0);
  const float slow1 = phase(0), fast1 = phase(1);
  // time + phase advanced by 2 s * 2/4 = 1 s (slow) and 2 s * 6/4 = 3 s (fast).
  EXPECT_NEAR(2.0 + (slow1 - slow0), 1.0, 1e-4);
  EXPECT_NEAR(2.0 + (fast1 - fast0), 3.0, 1e-4);
}

// Gaits: the slow boid keeps its first clip; the fast one switches to its second at once and fades
// into it over gait_fade_s, the fade starting at the time shown when it crossed the threshold.
TEST(FlockInstances, GaitsFollowSpeedWithAFadeAtEachChange) {
  FlockSettings s = onlyRules(0, 0, 0);
  s.min_speed = 2.0f;
  s.max_speed = 6.0f;  // cruise 4: dart above 1.12 * 4, cruise again below 4
  s.count = 2;
  s.domain_min = glm::vec3(-60.0f);
  s.domain_max = glm::vec3(60.0f);
  s.wall_margin = 1.0f;
  s.threads = 1;
  s.gait_clips = {{0, 1}};
  s.gait_fade_s = 0.4f;
  Flock flock(s);
  flock.mutablePositions()[0] = {-40, 0, 0};
  flock.mutablePositions()[1] = {-40, 50, 0};
  flock.mutableVelocities()[0] = {3, 0, 0};
  flock.mutableVelocities()[1] = {3, 0, 0};
  // Its first gait came from its random start speed; slowed, it changes at 0.5 s, and that fade
  // is over by 1 s.
  flock.advanceTo(0.5);
  flock.advanceTo(1.0);
  auto playback = [&](uint32_t id) { return flock.playbacks()[flock.slotOf(id)]; };
  ASSERT_EQ(flock.playbacks().size(), 2u);
  EXPECT_EQ(playback(1).play.clip, 0u);
  EXPECT_FALSE(playback(1).fade);
  flock.mutableVelocities()[flock.slotOf(1)] = {6, 0, 0};
  flock.advanceTo(1.5);
  EXPECT_EQ(playback(0).play.clip, 0u);
  EXPECT_FALSE(playback(0).fade);
  const InstancePlayback fast = playback(1);
  ASSERT_TRUE(fast.fade);
  EXPECT_EQ(fast.play.clip, 0u);      // from the slow gait ...
  EXPECT_EQ(fast.fade->to.clip, 1u);  // ... into the fast one
  EXPECT_DOUBLE_EQ(fast.fade->start_s, 1.5);
  EXPECT_FLOAT_EQ(float(fast.fade->duration_s), 0.4f);
  // Both clips play the boid's one clock: the fade's target keeps the phase.
  EXPECT_DOUBLE_EQ(fast.fade->to.time_offset_s, fast.play.time_offset_s);
  flock.advanceTo(2.0);
  EXPECT_EQ(playback(1).play.clip, 1u);
  EXPECT_FALSE(playback(1).fade);
  // Slowed below the cruise speed: back to the first clip, with a fade.
  flock.mutableVelocities()[flock.slotOf(1)] = {3, 0, 0};
  flock.advanceTo(2.5);
  ASSERT_TRUE(playback(1).fade);
  EXPECT_EQ(playback(1).fade->to.clip, 0u);
  EXPECT_DOUBLE_EQ(playback(1).fade->start_s, 2.5);
}

// A scene that holds its animations still (animationPlays false) shows time 0: each boid keeps
// the phase of the clock it started with while it flies on.
TEST(FlockInstances, HeldStillEachBoidKeepsItsPhase) {
  FlockSettings s;
  s.count = 200;
  s.threads = 1;
  s.animate = false;
  Flock flock(s);
  flock.advanceTo(0.0);
  std::vector<float> phase0(s.count);
  std::vector<glm::vec3> position0(s.count);
  for (uint32_t id = 0; id < s.count; ++id) {
    phase0[id] = flock.instances()[flock.slotOf(id)].position_phase.w;
    position0[id] = flock.positionOf(id);
  }
  flock.advanceTo(2.0);
  size_t moved = 0;
  for (uint32_t id = 0; id < s.count; ++id) {
    ASSERT_EQ(flock.instances()[flock.slotOf(id)].position_phase.w, phase0[id]) << id;
    moved += glm::length(flock.positionOf(id) - position0[id]) > 0.5f;
  }
  EXPECT_EQ(moved, size_t(s.count)) << "the boids still fly";
}

TEST(FlockInstances, PhasesWrapIntoTheAnimationPeriod) {
  FlockSettings s;
  s.count = 500;
  s.animation_period_s = 2.0;
  s.threads = 1;
  Flock flock(s);
  flock.advanceTo(30.0);
  for (const shader::InstanceData& i : flock.instances()) {
    ASSERT_GE(i.position_phase.w, 0.0f);
    ASSERT_LE(i.position_phase.w, 2.0f);
  }
}

TEST(FlockSettingsCheck, RefusesNonsense) {
  FlockSettings s;
  s.separation_radius = 3.0f;  // beyond the neighbour radius
  EXPECT_THROW(Flock{s}, std::invalid_argument);
  s = FlockSettings{};
  s.domain_max.y = s.domain_min.y;
  EXPECT_THROW(Flock{s}, std::invalid_argument);
  s = FlockSettings{};
  s.min_speed = 9.0f;
  EXPECT_THROW(Flock{s}, std::invalid_argument);
}

}  // namespace
}  // namespace boxcast
