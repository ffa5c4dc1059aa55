#include "demo_scenes/crowd.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/thread_pool.h"
#include "demo_scenes/split_mix.h"

namespace boxcast {
namespace {

// Characters per worker of a step, at least (ThreadPool::workersFor).
constexpr uint32_t kMinPerWorker = 2048;

ThreadPool& crowdPool() {
  static ThreadPool pool;
  return pool;
}

}  // namespace

Crowd::Crowd(const CrowdSettings& settings) : s_(settings), random_state_(0x5EED0000ull + settings.seed) {
  if (s_.count == 0 || s_.pack_count == 0) throw std::invalid_argument("a crowd needs characters and a pack");
  if (!(s_.walk_speed > 0.0f) || !(s_.keep_clear > 0.0f) || !(s_.fade_s > 0.0f) || !(s_.time_step > 0.0f))
    throw std::invalid_argument("a crowd's speeds, distances and times must be positive");
  if (s_.plaza_half_size <= 0.0f) s_.plaza_half_size = std::sqrt(4.0f * float(s_.count)) * 0.5f;
  SplitMix64 random{random_state_};
  const float h = s_.plaza_half_size;
  auto spot = [&] { return glm::vec3(float(random.uniform(-h, h)), 0.0f, float(random.uniform(-h, h))); };
  for (uint32_t i = 0; i < s_.count; ++i) {
    position_.push_back(spot());
    goal_.push_back(spot());
    velocity_.emplace_back(0.0f);
    // Some start at rest, so the first seconds hold both gaits and the fades between them.
    rest_left_.push_back(random.uniform(0, 1) < 0.3 ? float(random.uniform(0, s_.rest_s)) : 0.0f);
    heading_.push_back(float(random.uniform(-3.14159, 3.14159)));
    walk_clock_.push_back(random.uniform(0, 10));
    stand_clock_.push_back(random.uniform(0, 10));
    walking_.push_back(0);
    fade_start_.push_back(-1e9);
  }
  random_state_ = random.state;
  grid_.configure(glm::vec3(-h - 1.0f, -1.0f, -h - 1.0f), glm::vec3(h + 1.0f, 1.0f, h + 1.0f),
                  std::max(s_.keep_clear, 2.0f * h / 2048.0f));
  instances_.resize(s_.count);
  playbacks_.resize(s_.count);
  for (uint32_t i = 0; i < s_.count; ++i) choosePlayback(i);
}

void Crowd::advanceTo(double time_s) {
  while (time_s_ + s_.time_step <= time_s + 1e-9) step(s_.time_step);
}

size_t Crowd::walking() const { return size_t(std::count(walking_.begin(), walking_.end(), uint8_t(1))); }

void Crowd::step(float dt) {
  grid_.build(position_);
  std::vector<glm::vec3>& next_velocity = next_velocity_;
  next_velocity.resize(velocity_.size());
  const unsigned workers = ThreadPool::workersFor(0, s_.count, kMinPerWorker);
  auto steer = [&](unsigned w) {
    for (uint32_t i = sliceBegin(s_.count, workers, w); i < sliceBegin(s_.count, workers, w + 1); ++i) {
      const glm::vec3 p = position_[i];
      glm::vec3 wanted(0.0f);
      const glm::vec3 to_goal = goal_[i] - p;
      const float distance = glm::length(to_goal);
      if (rest_left_[i] <= 0.0f && distance > 1e-3f) wanted = to_goal * (s_.walk_speed / distance);
      // Keep clear: neighbours closer than keep_clear push apart, harder the closer.
      glm::vec3 push(0.0f);
      grid_.forEachRun(grid_.cellCoords(p), [&](uint32_t begin, uint32_t end) {
        for (uint32_t k = begin; k < end; ++k) {
          const uint32_t j = grid_.sorted()[k];
          const glm::vec3 d = p - position_[j];
          const float d2 = d.x * d.x + d.z * d.z;
          if (j == i || d2 >= s_.keep_clear * s_.keep_clear) continue;
          push += d2 > 1e-8f ? d * (1.0f / d2 - 1.0f / (s_.keep_clear * s_.keep_clear)) * 2.0f
                             : glm::vec3(float(i % 3) - 1.0f, 0.0f, float(i % 2) - 0.5f);
        }
      });
      glm::vec3 v = velocity_[i] + ((wanted - velocity_[i]) * 2.0f + push) * dt;
      v.y = 0.0f;
      const float speed = glm::length(v), top = 1.5f * s_.walk_speed;
      next_velocity[i] = speed > top ? v * (top / speed) : v;
    }
  };
  crowdPool().forEachWorker(workers, steer);
  velocity_.swap(next_velocity);
  time_s_ += dt;
  SplitMix64 random{random_state_};
  const float h = s_.plaza_half_size;
  for (uint32_t i = 0; i < s_.count; ++i) {
    glm::vec3& p = position_[i];
    p = glm::clamp(p + velocity_[i] * dt, glm::vec3(-h, 0.0f, -h), glm::vec3(h, 0.0f, h));
    const float speed = glm::length(velocity_[i]);
    if (speed > 0.05f) heading_[i] = std::atan2(velocity_[i].x, velocity_[i].z);
    if (rest_left_[i] > 0.0f) {
      rest_left_[i] -= dt;
      if (rest_left_[i] <= 0.0f)
        goal_[i] = glm::vec3(float(random.uniform(-h, h)), 0.0f, float(random.uniform(-h, h)));
    } else if (glm::length(goal_[i] - p) < 0.5f) {
      rest_left_[i] = float(random.uniform(0.2, s_.rest_s));
    }
    // Each clip's clock runs on: the walk as fast as the feet go, the stand at its own pace.
    walk_clock_[i] += double(dt) * double(speed) / s_.walk_clip_pace;
    stand_clock_[i] += double(dt);
    const uint8_t walks = speed > 0.5f * s_.walk_speed;
    if (walks != walking_[i]) {
      walking_[i] = walks;
      fade_start_[i] = time_s_;
    }
    choosePlayback(i);
  }
  random_state_ = random.state;
}

void Crowd::choosePlayback(uint32_t i) {
  // A clip's time at scene time T is (T + offset): offset = clock - now plays the clock from now.
  const ClipPlay walk{s_.walk_clip, walk_clock_[i] - time_s_, 1.0};
  const ClipPlay stand{s_.stand_clip, stand_clock_[i] - time_s_, 1.0};
  InstancePlayback& playback = playbacks_[i];
  playback.play = walking_[i] ? walk : stand;
  playback.fade.reset();
  if (time_s_ - fade_start_[i] < s_.fade_s) {
    playback.play = walking_[i] ? stand : walk;
    playback.fade = ClipFade{walking_[i] ? walk : stand, fade_start_[i], s_.fade_s};
  }
  const float yaw = heading_[i] + s_.model_yaw;
  shader::InstanceData& inst = instances_[i];
  inst.position_phase = glm::vec4(position_[i] + glm::vec3(0.0f, s_.lift, 0.0f), 0.0f);
  inst.rotation = glm::vec4(0.0f, std::sin(0.5f * yaw), 0.0f, std::cos(0.5f * yaw));
  inst.scale_pack = glm::vec4(glm::vec3(s_.scale), float(i % s_.pack_count));
  inst.pose = glm::uvec4(0);
}

}  // namespace boxcast
