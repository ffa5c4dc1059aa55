#include "scene_runner/scene_instances.h"

#include <algorithm>
#include <cmath>

#include "animation.h"
#include "core/input_error.h"
#include "demo_scenes/asteroid_ring.h"
#include "demo_scenes/crowd.h"
#include "demo_scenes/flock.h"

namespace boxcast {

namespace {

// The crowd of `set`, its clips found by name in its first pack (every pack of a crowd must hold
// both), its characters' feet on the ground by that pack's box.
std::unique_ptr<Simulation> makeCrowd(const SceneInstanceSet& set, const std::vector<Pack>& packs) {
  CrowdSettings settings;
  settings.count = set.count;
  settings.seed = set.seed;
  settings.pack_count = uint32_t(set.packs.size());
  const SceneCrowd& c = set.crowd;
  settings.scale = c.scale;
  settings.model_yaw = c.model_yaw_degrees * float(M_PI / 180.0);
  settings.plaza_half_size = c.plaza_half_size;
  settings.walk_speed = c.walk_speed;
  settings.walk_clip_pace = c.walk_clip_pace;
  for (size_t k = 0; k < set.packs.size(); ++k) {
    const size_t p = set.packs[k];
    const std::optional<Animation>& a = p < packs.size() ? packs[p].manifest.animation : std::nullopt;
    const std::string where = "crowd: pack " + std::to_string(p);
    if (!a) throw InputError(where + " is still; a crowd needs clips '" + c.walk_clip + "' and '" + c.stand_clip + "'");
    const int walk = findClip(*a, c.walk_clip), stand = findClip(*a, c.stand_clip);
    if (walk < 0 || stand < 0)
      throw InputError(where + " has no clip '" + (walk < 0 ? c.walk_clip : c.stand_clip) + "' (walk_clip, stand_clip)");
    if (k > 0 && (walk != int(settings.walk_clip) || stand != int(settings.stand_clip)))
      throw InputError(where + " holds the clips in another order than pack " + std::to_string(set.packs[0]));
    settings.walk_clip = uint32_t(walk);
    settings.stand_clip = uint32_t(stand);
    if (k == 0) settings.lift = -packs[p].manifest.box.min.y * c.scale;
  }
  return std::make_unique<Crowd>(settings);
}

}  // namespace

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
  if (set.simulation == "crowd") return makeCrowd(set, packs);
  FlockSettings settings = set.flock;
  settings.count = set.count;
  settings.seed = set.seed;
  settings.pack_count = uint32_t(set.packs.size());
  // Phases wrap at the packs' animation loop, when the animated ones share one.
  double period = 0.0;
  bool shared = true;
  for (uint32_t p : set.packs) {
    if (p >= packs.size() || !packs[p].manifest.animation) continue;
    // The flock plays each pack's first clip (its phase the clip's time offset).
    const double loop = packs[p].manifest.animation->clips.at(0).duration_s();
    shared &= period == 0.0 || std::abs(loop - period) < 1e-9;
    period = loop;
  }
  settings.animation_period_s = shared ? period : 0.0;
  // Gaits where a species' pack holds two clips or more: its first the slow gait, its second the
  // fast (a fish's cruise and dart, a bird's flap and glide); a species with one clip keeps it.
  bool any_gaits = false;
  std::vector<std::array<uint32_t, 2>> gaits;
  for (uint32_t p : set.packs) {
    const bool two = p < packs.size() && packs[p].manifest.animation && packs[p].manifest.animation->clips.size() >= 2;
    gaits.push_back(two ? std::array<uint32_t, 2>{0, 1} : std::array<uint32_t, 2>{0, 0});
    any_gaits = any_gaits || two;
  }
  if (any_gaits) settings.gait_clips = gaits;
  settings.animate = animation_plays;
  return std::make_unique<Flock>(settings);
}

std::vector<InstancePlayback> resolvePlaybacks(const SceneInstanceSet& set, const std::vector<Pack>& packs) {
  std::vector<InstancePlayback> out;
  for (size_t i = 0; i < set.instances.size(); ++i) {
    const shader::InstanceData& inst = set.instances[i];
    InstancePlayback playback = playbackOf(inst, {}, i);
    if (i >= set.playbacks.size()) {
      out.push_back(playback);
      continue;
    }
    const ScenePlayback& named = set.playbacks[i];
    const size_t p = size_t(inst.scale_pack.w);
    const std::optional<Animation>& animation = p < packs.size() ? packs[p].manifest.animation : std::nullopt;
    auto clipIndex = [&](const std::string& name, const char* key) -> uint32_t {
      if (!animation) throw InputError(named.field + ": '" + key + "' names a clip of pack " + std::to_string(p) + ", which is still");
      const int c = findClip(*animation, name);
      if (c < 0) {
        std::string list;
        for (const ClipEntry& e : animation->clips) list += (list.empty() ? "" : ", ") + e.name;
        throw InputError(named.field + ": clip '" + name + "' is not in pack " + std::to_string(p) + " (its clips: " + list + ")");
      }
      return uint32_t(c);
    };
    if (!named.clip.empty()) playback.play.clip = clipIndex(named.clip, "clip");
    playback.play.speed = named.speed;
    if (named.fade) {
      ClipFade fade;
      fade.to = {clipIndex(named.fade->to, "fade.to"), named.fade->time_offset_s, named.fade->speed};
      fade.start_s = named.fade->start_s;
      fade.duration_s = named.fade->duration_s;
      playback.fade = fade;
    }
    if (animation) checkPlayback(*animation, playback, named.field);
    out.push_back(playback);
  }
  return out;
}

InstancePlayback playbackOf(const shader::InstanceData& instance, const std::vector<InstancePlayback>& playbacks,
                            size_t i) {
  if (i < playbacks.size()) return playbacks[i];
  InstancePlayback playback;
  playback.play.time_offset_s = instance.position_phase.w;
  return playback;
}

void writePoses(std::vector<shader::InstanceData>& instances, const std::vector<InstancePlayback>& playbacks,
                const std::vector<const Animation*>& pack_animations, double time_s) {
  for (size_t i = 0; i < instances.size(); ++i) {
    shader::InstanceData& inst = instances[i];
    const size_t p = size_t(inst.scale_pack.w);
    const Animation* animation = p < pack_animations.size() ? pack_animations[p] : nullptr;
    if (!animation) {
      inst.pose = glm::uvec4(0);
      continue;
    }
    const FramePick pick = framePick(*animation, playbackOf(inst, playbacks, i), time_s);
    const uint32_t share = uint32_t(std::lround(double(pick.weight_b) * double(shader::kPoseWeightOne)));
    inst.pose = glm::uvec4(pick.frame_a, pick.frame_b, std::min(share, shader::kPoseWeightOne), 0u);
    const std::vector<FrameBounds>& bounds = animation->planar_frame_bounds;
    if (pick.frame_a < bounds.size() && pick.frame_b < bounds.size()) {
      const FrameBounds& a = bounds[pick.frame_a];
      const FrameBounds& b = bounds[pick.frame_b];
      inst.pose.w = shader::animationPoseBoundsWord(glm::min(a.lo, b.lo), glm::max(a.hi, b.hi));
    }
  }
}

SceneInstances::SceneInstances(const Scene& scene, const std::vector<Pack>& packs) : playing_(animationPlays(scene)) {
  for (const Pack& pack : packs) animations_.push_back(pack.manifest.animation ? &*pack.manifest.animation : nullptr);
  for (const SceneInstanceSet& set : scene.instance_sets) {
    if (set.simulation.empty()) {
      std::vector<InstancePlayback> playbacks = resolvePlaybacks(set, packs);
      fixed_.insert(fixed_.end(), set.instances.begin(), set.instances.end());
      fixed_playbacks_.insert(fixed_playbacks_.end(), playbacks.begin(), playbacks.end());
      continue;
    }
    simulations_.emplace_back(makeSimulation(set, packs, playing_), set.packs);
  }
  for (const shader::InstanceData& inst : fixed_) {
    const size_t p = size_t(inst.scale_pack.w);
    posed_ = posed_ || (p < animations_.size() && animations_[p]);
  }
  for (const auto& entry : simulations_)
    for (uint32_t p : entry.second) posed_ = posed_ || (p < animations_.size() && animations_[p]);
}

const std::vector<shader::InstanceData>& SceneInstances::at(double time_s) {
  shown_s_ = playing_ ? time_s : 0.0;
  if (simulations_.empty() && !posed_) return fixed_;  // nothing moves: no per-frame copy (and version() stays 1)
  ++updates_;
  all_ = fixed_;
  all_playbacks_ = fixed_playbacks_;
  for (auto& [simulation, packs] : simulations_) {
    simulation->advanceTo(time_s);
    const std::span<const InstancePlayback> chosen = simulation->playbacks();
    const std::span<const shader::InstanceData> moved = simulation->instances();
    for (size_t k = 0; k < moved.size(); ++k) {
      shader::InstanceData inst = moved[k];
      inst.scale_pack.w = float(packs[size_t(inst.scale_pack.w)]);  // simulation's pack k -> scene pack
      all_playbacks_.push_back(k < chosen.size() ? chosen[k] : playbackOf(inst, {}, 0));
      all_.push_back(inst);
    }
  }
  writePoses(all_, all_playbacks_, animations_, shown_s_);
  return all_;
}

bool SceneInstances::trigger(std::string_view action) {
  for (auto& entry : simulations_)
    if (entry.first->trigger(action)) return true;
  return false;
}

}  // namespace boxcast
