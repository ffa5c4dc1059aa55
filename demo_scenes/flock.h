// A school of fish (or a flock of birds): Reynolds' boids ("Flocks, Herds, and Schools: A
// Distributed Behavioral Model", SIGGRAPH 1987) with what a real school needs beyond his three
// rules: a bounded domain with soft walls, obstacles to steer around, a predator it scatters from,
// speed limits, a fixed time step and a seed that fixes every run.
//
// Neighbours come from a uniform grid of cells the size of the neighbour radius, rebuilt by a
// counting sort every step (neighbour_grid.h); the step runs in parallel on the project's worker
// pool (core/thread_pool.h). Every boid's new state depends only on the previous step's, summed in
// the grid's fixed order, so the result is the same bit for bit on any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "demo_scenes/neighbour_grid.h"
#include "demo_scenes/simulation.h"
#include "scene/flock_settings.h"
#include "gpu_types.h"

namespace boxcast {

class ThreadPool;

// Throws std::invalid_argument naming the first setting out of range (scene files check their
// fields first, with the field's name).
void checkFlockSettings(const FlockSettings& settings);

// The cube of side `side` centred on the origin scaled so that `count` boids fill it at about
// `per_neighbourhood` boids per neighbour_radius^3: how the demo and the bench size a domain.
glm::vec3 flockDomainHalfSize(uint32_t count, float neighbour_radius, float per_neighbourhood, float aspect_y);

class Flock final : public Simulation {
 public:
  explicit Flock(const FlockSettings& settings);
  Flock(Flock&&) noexcept;
  Flock& operator=(Flock&&) noexcept;
  ~Flock() override;

  // Simulation: fixed steps up to time_s, then the instances. Each boid's model +x points along
  // its velocity and +y up, banked into its turn; its phase advances with its speed (a boid at
  // twice the cruise speed plays its animation twice as fast).
  void advanceTo(double time_s) override;
  std::span<const shader::InstanceData> instances() const override { return instances_; }
  // With gaits: each boid's clip (its gait) and fade; else none.
  std::span<const InstancePlayback> playbacks() const override { return playbacks_; }
  bool trigger(std::string_view action) override;

  // One fixed step of settings().time_step.
  void step();

  // The state is kept in the grid's cell order of the last step ("slots"): slot k holds boid
  // ids()[k]. Before the first step slot k is boid k. instances() are in slot order too.
  uint32_t size() const { return uint32_t(position_.size()); }
  std::span<const glm::vec3> positions() const { return position_; }
  std::span<const glm::vec3> velocities() const { return velocity_; }
  std::span<const uint32_t> ids() const { return ids_; }
  std::span<glm::vec3> mutablePositions() { return position_; }  // tests: set up layouts
  std::span<glm::vec3> mutableVelocities() { return velocity_; }
  // Boid `id`'s slot (a linear search: for tests and tools, not per frame).
  uint32_t slotOf(uint32_t id) const;
  glm::vec3 positionOf(uint32_t id) const { return position_[slotOf(id)]; }
  glm::vec3 velocityOf(uint32_t id) const { return velocity_[slotOf(id)]; }
  double time() const { return time_s_; }
  uint64_t steps() const { return steps_; }
  // Times the hard boundary had to catch a boid that the soft walls or an obstacle's margin did
  // not turn in time (0 in a well-tuned flock; the positions stay inside regardless).
  uint64_t boundaryContacts() const { return contacts_; }
  bool predatorActive() const { return predator_active_; }
  glm::vec3 predatorPosition() const { return predator_position_; }
  glm::vec3 predatorVelocity() const { return predator_velocity_; }
  void setPredator(bool active);
  const FlockSettings& settings() const { return settings_; }
  // Writes instances() from the current state (advanceTo does it; tests call it after step()).
  void updateInstances();

 private:
  struct Sorted;  // the boids in the grid's order, structure of arrays
  void stepRange(unsigned worker, uint32_t begin, uint32_t end);
  // Slot `slot`'s gait at speed_over_cruise (switched, with its fade, when it crosses a threshold).
  InstancePlayback gaitPlayback(uint32_t slot, double phase, float speed_over_cruise, double shown_s);

  FlockSettings settings_;
  std::vector<glm::vec3> position_, velocity_;
  std::vector<uint8_t> species_;
  std::vector<float> scale_, bank_;   // bank: roll about the heading (radians), smoothed
  std::vector<double> clock_;         // animation time (s): advances at speed / cruise speed
  std::vector<uint32_t> ids_;         // the boid in each slot
  std::vector<uint32_t> slot_cell_;   // the grid cell of each slot
  // The next order's arrays, swapped in each step (kept to allocate nothing once warm).
  std::vector<uint8_t> next_species_;
  std::vector<float> next_scale_, next_bank_;
  std::vector<double> next_clock_;
  std::vector<uint32_t> next_ids_;
  std::unique_ptr<Sorted> sorted_;
  NeighbourGrid grid_;
  std::vector<shader::InstanceData> instances_;
  std::vector<InstancePlayback> playbacks_;  // with gaits, per slot (the predator plays a fish's slow gait)
  std::vector<uint8_t> gait_;               // per boid id: 0 slow, 1 fast
  std::vector<double> gait_since_;          // per boid id: the shown time its gait last changed
  std::vector<uint64_t> worker_contacts_;
  std::shared_ptr<ThreadPool> pool_;
  double time_s_ = 0.0, shown_time_s_ = 0.0;  // simulated; last asked by advanceTo
  uint64_t steps_ = 0, contacts_ = 0;
  bool predator_active_ = false;
  glm::vec3 predator_position_{0.0f}, predator_velocity_{0.0f};
  uint32_t predator_target_ = 0;
  uint64_t random_state_ = 0;
};

}  // namespace boxcast
