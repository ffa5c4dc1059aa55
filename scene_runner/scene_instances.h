// A scene's instances: the listed ones, which never move, and those of its simulations, each
// behind the one Simulation interface (demo_scenes/simulation.h) and mapped onto the scene's packs.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "core/pack.h"
#include "demo_scenes/simulation.h"
#include "runtime/scene.h"

namespace boxcast {

// The simulation an instance set names ("asteroid-ring", "flock"), or null for a listed set.
// packs: the scene's packs (a flock wraps its phases to their animation loop); animation_plays:
// animationPlays(scene) (a flock's animation clocks run only then).
std::unique_ptr<Simulation> makeSimulation(const SceneInstanceSet& set, const std::vector<Pack>& packs,
                                           bool animation_plays);

class SceneInstances {
 public:
  SceneInstances(const Scene& scene, const std::vector<Pack>& packs);

  // Every instance at time_s (seconds since the start), pack indices the scene's.
  const std::vector<shader::InstanceData>& at(double time_s);
  // Changes whenever at() may have returned different instances (DrawOrder::instances_version):
  // listed instances never move, so the renderer uploads them once.
  uint64_t version() const { return simulations_.empty() ? 1 : updates_; }
  // Passes the action to the first simulation, in the scene's order, that has it (the demo's
  // predator hunts the fish, not the birds listed after them); false when none has it.
  bool trigger(std::string_view action);

 private:
  uint64_t updates_ = 0;
  std::vector<shader::InstanceData> fixed_, all_;
  std::vector<std::pair<std::unique_ptr<Simulation>, std::vector<uint32_t>>> simulations_;
};

}  // namespace boxcast
