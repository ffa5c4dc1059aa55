#include "scene_runner/scene_instances.h"

#include <cmath>

#include "demo_scenes/asteroid_ring.h"
#include "demo_scenes/flock.h"

namespace boxcast {

std::unique_ptr<Simulation> makeSimulation(const SceneInstanceSet& set, const std::vector<Pack>& packs,
                                           bool animation_plays) {
  if (set.simulation.empty()) return nullptr;
  if (set.simulation == "asteroid-ring") {
    AsteroidRingSettings settings;
    settings.count = set.count;
    settings.seed = set.seed;
    settings.pack_count = uint32_t(set.packs.size());
    return std::make_unique<AsteroidRing>(settings);
  }
  FlockSettings settings = set.flock;
  settings.count = set.count;
  settings.seed = set.seed;
  settings.pack_count = uint32_t(set.packs.size());
  // Phases wrap at the packs' animation loop, when the animated ones share one.
  double period = 0.0;
  bool shared = true;
  for (uint32_t p : set.packs) {
    if (p >= packs.size() || !packs[p].manifest.animation) continue;
    const Animation& a = *packs[p].manifest.animation;
    const double loop = double(a.frame_count) / double(a.frames_per_second);
    shared &= period == 0.0 || std::abs(loop - period) < 1e-9;
    period = loop;
  }
  settings.animation_period_s = shared ? period : 0.0;
  settings.animate = animation_plays;
  return std::make_unique<Flock>(settings);
}

SceneInstances::SceneInstances(const Scene& scene, const std::vector<Pack>& packs) {
  for (const SceneInstanceSet& set : scene.instance_sets) {
    if (set.simulation.empty()) {
      fixed_.insert(fixed_.end(), set.instances.begin(), set.instances.end());
      continue;
    }
    simulations_.emplace_back(makeSimulation(set, packs, animationPlays(scene)), set.packs);
  }
}

const std::vector<shader::InstanceData>& SceneInstances::at(double time_s) {
  if (simulations_.empty()) return fixed_;  // nothing moves: no per-frame copy (and version() stays 1)
  ++updates_;
  all_ = fixed_;
  for (auto& [simulation, packs] : simulations_) {
    simulation->advanceTo(time_s);
    for (shader::InstanceData inst : simulation->instances()) {
      inst.scale_pack.w = float(packs[size_t(inst.scale_pack.w)]);  // simulation's pack k -> scene pack
      all_.push_back(inst);
    }
  }
  return all_;
}

bool SceneInstances::trigger(std::string_view action) {
  for (auto& entry : simulations_)
    if (entry.first->trigger(action)) return true;
  return false;
}

}  // namespace boxcast
