// A scene's instances: the listed ones, which never move, and those of its simulations, each
// behind the one Simulation interface (demo_scenes/simulation.h) and mapped onto the scene's packs.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "core/clip_playback.h"
#include "core/pack.h"
#include "demo_scenes/simulation.h"
#include "scene/scene.h"

namespace boxcast {

// The simulation an instance set names ("asteroid-ring", "flock"), or null for a listed set.
// packs: the scene's packs (a flock wraps its phases to their animation loop); animation_plays:
// animationPlays(scene) (a flock's animation clocks run only then).
std::unique_ptr<Simulation> makeSimulation(const SceneInstanceSet& set, const std::vector<Pack>& packs,
                                           bool animation_plays);

// Each listed instance's playback with its clip names resolved against its pack's clip table
// (default: the first clip at speed 1 from the instance's phase). InputError naming the scene's
// field for a clip the pack lacks, or a clip or fade on an instance of a still pack.
std::vector<InstancePlayback> resolvePlaybacks(const SceneInstanceSet& set, const std::vector<Pack>& packs);

// Writes every instance's pose (InstanceData::pose) at `time_s`: what framePick chooses for an
// instance of an animated pack (its playback, or for an instance without one, playbacks shorter
// than the instances, the first clip from its phase), zero for a still pack's; pose.w the part of
// the box its two frames hold (Animation::planar_frame_bounds, when the pack has them).
void writePoses(std::vector<shader::InstanceData>& instances, const std::vector<InstancePlayback>& playbacks,
                const std::vector<const Animation*>& pack_animations, double time_s);

// The playback of instance `i`: playbacks[i], or the first clip from its phase.
InstancePlayback playbackOf(const shader::InstanceData& instance, const std::vector<InstancePlayback>& playbacks,
                            size_t i);

class SceneInstances {
 public:
  SceneInstances(const Scene& scene, const std::vector<Pack>& packs);

  // Every instance at time_s (seconds since the start), pack indices the scene's, posed at the
  // time animations show (time_s, or 0 when the scene holds them still).
  const std::vector<shader::InstanceData>& at(double time_s);
  // Each instance's playback, in at()'s order (its animation's clip, offset, speed and fade).
  const std::vector<InstancePlayback>& playbacks() const { return all_playbacks_; }
  // The time the poses of the last at() show.
  double shownTime() const { return shown_s_; }
  // Changes whenever at() may have returned different instances (DrawOrder::instances_version):
  // still listed instances never change, so the renderer uploads them once.
  uint64_t version() const { return simulations_.empty() && !posed_ ? 1 : updates_; }
  // Passes the action to the first simulation, in the scene's order, that has it (the demo's
  // predator hunts the fish, not the birds listed after them); false when none has it.
  bool trigger(std::string_view action);

 private:
  uint64_t updates_ = 0;
  bool playing_ = true;  // animationPlays(scene)
  bool posed_ = false;   // some instance is of an animated pack
  double shown_s_ = 0.0;
  std::vector<const Animation*> animations_;  // per pack (null: still)
  std::vector<shader::InstanceData> fixed_, all_;
  std::vector<InstancePlayback> fixed_playbacks_, all_playbacks_;
  std::vector<std::pair<std::unique_ptr<Simulation>, std::vector<uint32_t>>> simulations_;
};

}  // namespace boxcast
