// The asteroid-ring scene's simulation: asteroids on circular Kepler orbits about a planet at the
// origin, ring normal +y, each spinning about its own axis. update() is a pure function of time.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "demo_scenes/simulation.h"
#include "gpu_types.h"

namespace boxcast {

class ThreadPool;

struct AsteroidRingSettings {
  uint32_t count = 10000;
  float planet_radius = 10;  // units; the planet itself is drawn as a polygon mesh
  float inner_radius = 16;   // orbit radii lie in [inner_radius, outer_radius] (units)
  float outer_radius = 30;
  float thickness = 1.5;  // full height of the ring: |y| <= thickness / 2 (units)
  float min_scale = 0.08, max_scale = 0.35;  // base scale of an asteroid of radius ~1
  uint32_t pack_count = 3;                   // asteroids are spread over packs 0..pack_count-1
  uint32_t seed = 1;
  unsigned threads = 0;  // update()'s workers; 0: one per hardware thread
};

class AsteroidRing final : public Simulation {
 public:
  // Gravitational parameter G*M of the planet (units^3 / s^2): an orbit at r = 16 takes ~40 s.
  static constexpr double kGravitationalParameter = 100.0;

  explicit AsteroidRing(const AsteroidRingSettings& settings);

  // Angular speed (rad/s) of a circular orbit of radius r: sqrt(GM / r^3), Kepler's third law.
  static double angularSpeed(double orbit_radius);

  // Positions and rotations at time_s (seconds since the start; any magnitude, angles are reduced
  // in double precision). Scale, pack and phase do not change.
  void update(double time_s);
  void advanceTo(double time_s) override { update(time_s); }
  std::span<const shader::InstanceData> instances() const override { return instances_; }

  const AsteroidRingSettings& settings() const { return settings_; }

 private:
  struct Orbit {
    double radius;         // units
    double angular_speed;  // rad/s
    double start_angle;    // rad, measured in the orbit plane from the ascending node
    glm::dvec3 node;       // unit, in the x-z plane: where the orbit crosses y = 0 going up
    glm::dvec3 ahead;      // unit, in the orbit plane, 90 degrees past the node
    glm::dvec3 spin_axis;  // unit
    double spin_rate;      // rad/s
    glm::dquat start_rotation;
  };

  AsteroidRingSettings settings_;
  std::vector<Orbit> orbits_;
  std::vector<shader::InstanceData> instances_;
  unsigned workers_ = 1;              // update() shares the orbits out over these
  std::shared_ptr<ThreadPool> pool_;  // with more than one worker
};

}  // namespace boxcast
