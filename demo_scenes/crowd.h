// A crowd on a plaza: characters walk to goals picked at random, keep clear of each other, and
// stop a while at each goal. Each one's animation follows its gait: the walk clip while it moves,
// played as fast as it walks (its own clock, so a change of pace never jumps a frame), the stand
// clip while it rests, and a fade from one into the other whenever it starts or stops.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/clip_playback.h"
#include "demo_scenes/neighbour_grid.h"
#include "demo_scenes/simulation.h"

namespace boxcast {

struct CrowdSettings {
  uint32_t count = 10000;
  uint32_t seed = 1;
  uint32_t pack_count = 1;     // characters spread over packs 0..pack_count-1
  float plaza_half_size = 0.0f;  // metres (0: room for about 4 m^2 a character)
  float walk_speed = 1.4f;     // metres a second, a person's pace
  float keep_clear = 0.8f;     // metres: closer neighbours push apart
  float rest_s = 3.0f;         // the longest rest at a goal (each rest lasts 0..rest_s)
  float fade_s = 0.3f;         // a change of gait fades over this long
  // The character: scale (pack units to metres), the height its origin stands above its feet
  // (metres, after scaling), and the turn (about +y, radians) that faces its model along +z.
  float scale = 1.0f, lift = 0.0f, model_yaw = 0.0f;
  uint32_t walk_clip = 0, stand_clip = 1;  // indices into the pack's clip table
  double walk_clip_pace = 1.4;             // metres a second the walk clip shows at speed 1
  float time_step = 1.0f / 30.0f;
};

class Crowd final : public Simulation {
 public:
  explicit Crowd(const CrowdSettings& settings);

  void advanceTo(double time_s) override;
  std::span<const shader::InstanceData> instances() const override { return instances_; }
  std::span<const InstancePlayback> playbacks() const override { return playbacks_; }

  // Characters walking (the rest stand or fade), for tests and the demo's line.
  size_t walking() const;

 private:
  void step(float dt);
  void choosePlayback(uint32_t i);

  CrowdSettings s_;
  double time_s_ = 0.0;
  std::vector<glm::vec3> position_, velocity_, goal_;
  std::vector<glm::vec3> next_velocity_;  // a step's new velocities, swapped in (kept: no allocation per step)
  std::vector<float> rest_left_, heading_;
  std::vector<double> walk_clock_, stand_clock_;  // each clip's own time, advanced by its pace
  std::vector<uint8_t> walking_;
  std::vector<double> fade_start_;  // when the gait last changed
  std::vector<shader::InstanceData> instances_;
  std::vector<InstancePlayback> playbacks_;
  NeighbourGrid grid_;
  uint64_t random_state_;
};

}  // namespace boxcast
