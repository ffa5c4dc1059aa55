// A flock's settings as a scene names them ("simulation": "flock"): plain values, so the scene layer
// reads and checks them without the boids themselves (demo_scenes/flock.h runs them).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast {

struct SphereObstacle {
  glm::vec3 centre{0.0f};
  float radius = 1.0f;  // units
};

enum class NeighbourSearch { kGrid, kBruteForce };

struct FlockSettings {
  uint32_t count = 10000;
  uint32_t seed = 1;
  uint32_t pack_count = 1;  // boids are spread over packs (species) 0..pack_count-1
  // A boid aligns with and is drawn to the boids of its own species within neighbour_radius, and
  // keeps clear of every boid within separation_radius (<= neighbour_radius). Units.
  float neighbour_radius = 2.0f;
  float separation_radius = 0.8f;
  // Weights of the rules (accelerations, units/s^2 per unit of the rule's vector).
  float separation_weight = 6.0f, alignment_weight = 2.0f, cohesion_weight = 1.0f;
  // Soft walls: within wall_margin of a face of the domain a boid is pushed inwards, up to
  // wall_weight units/s^2 at the face. Obstacles likewise within obstacle_margin of their surface.
  float wall_weight = 40.0f, wall_margin = 4.0f;
  float obstacle_weight = 60.0f, obstacle_margin = 2.0f;
  // The predator chases the school at predator_speed; boids within predator_radius flee, up to
  // predator_weight units/s^2 close to it.
  float predator_weight = 40.0f, predator_radius = 8.0f, predator_speed = 7.0f;
  bool predator = false;  // released from the start (else trigger("predator") releases it)
  float min_speed = 2.0f, max_speed = 5.0f;  // units/s
  float max_acceleration = 12.0f;            // of the three rules together (units/s^2)
  double time_step = 1.0 / 60.0;             // seconds
  glm::vec3 domain_min{-30.0f, -12.0f, -30.0f}, domain_max{30.0f, 12.0f, 30.0f};
  std::vector<SphereObstacle> obstacles;
  // Sizes: each boid's scale is uniform in [min_scale, max_scale], times its species' pack_scale
  // (empty: 1 for every species).
  float min_scale = 0.8f, max_scale = 1.2f;
  std::vector<float> pack_scale;
  // Instance phases are wrapped modulo this (the packs' animation loop, frame_count / fps
  // seconds) so they stay small; 0: not wrapped.
  double animation_period_s = 0.0;
  // Whether the animation clocks run (false: the scene holds its animations still, and each boid
  // shows the frame of the clock it started with, at a shown time of 0).
  bool animate = true;
  // Gaits: a species given two clips here {slow, fast} (indices into its pack's clip table)
  // plays the fast one once it swims or flies faster than fast_gait of the cruise speed, the
  // slow one again below slow_gait (between them it keeps the one it has), and fades from one
  // into the other over gait_fade_s. One entry per species, or none: every boid plays its pack's
  // first clip.
  std::vector<std::array<uint32_t, 2>> gait_clips;
  float slow_gait = 1.0f, fast_gait = 1.12f, gait_fade_s = 0.4f;
  // Seconds simulated before time 0 (in fixed steps, when the flock is made), so that a scene
  // opens on a school that has formed rather than on the random start.
  double settle_s = 0.0;
  unsigned threads = 0;  // 0: one per hardware thread
  NeighbourSearch search = NeighbourSearch::kGrid;
};

}  // namespace boxcast
