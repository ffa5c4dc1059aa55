// What moves a scene's instances: the asteroid ring (a pure function of time) and the flock (a
// fixed-step boids simulation) both sit behind this, and the scene runner (scene_runner/) calls
// nothing else, so a new simulation needs no change to the frame loop.
#pragma once

#include <span>
#include <string_view>

#include "core/clip_playback.h"
#include "gpu_types.h"

namespace boxcast {

class Simulation {
 public:
  virtual ~Simulation() = default;

  // Brings the instances to time_s (seconds since the start). A stepped simulation takes as many
  // fixed steps as fit (never a step of another size), so the result does not depend on how
  // often it is called; time never runs backwards (an earlier time leaves the state as it is).
  virtual void advanceTo(double time_s) = 0;

  // The instances at the last advanceTo; pack indices (scale_pack.w) are the simulation's own,
  // 0..packs-1, which the caller maps onto its scene's packs.
  virtual std::span<const shader::InstanceData> instances() const = 0;

  // Each instance's animation (clip indices into its pack's clip table, in instances()' order), or
  // none: then each plays its pack's first clip from its phase (InstanceData::position_phase.w).
  virtual std::span<const InstancePlayback> playbacks() const { return {}; }

  // An action a viewer asks for by name (the flock: "predator" releases or recalls it). Returns
  // false when this simulation has no such action.
  virtual bool trigger(std::string_view /*action*/) { return false; }
};

}  // namespace boxcast
