#include "core/clip_playback.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/input_error.h"

namespace boxcast {
namespace {

// The clip's frame position (frames from its first, fractional) at scene time `time_s`, reduced
// in frame units: (T + offset) * speed * fps is exact in long double for whole-second times and
// binary fractions up to 2^31 s, and fmod is exact, so a frame boundary never lands a frame early
// (reducing in seconds first would round the loop's length, N / fps, and could).
long double framePosition(const ClipEntry& clip, const ClipPlay& play, double time_s) {
  const long double x = ((long double)time_s + play.time_offset_s) * play.speed * clip.frames_per_second;
  const long double n = clip.frame_count;
  if (clip.loop) {
    const long double wrapped = std::fmod(x, n);
    return wrapped < 0.0L ? wrapped + n : wrapped;
  }
  return std::clamp(x, 0.0L, n - 1.0L);
}

// Atlas frame of clip frame `k` (any integer): wrapped in a loop, held at the ends otherwise.
uint32_t atlasFrame(const ClipEntry& clip, long long k) {
  const long long n = clip.frame_count;
  k = clip.loop ? ((k % n) + n) % n : std::clamp(k, 0ll, n - 1);
  return uint32_t(clip.first_frame + k);
}

uint32_t nearestFrame(const ClipEntry& clip, const ClipPlay& play, double time_s) {
  return atlasFrame(clip, (long long)std::llround(framePosition(clip, play, time_s)));
}

}  // namespace

double clipTime(const ClipEntry& clip, const ClipPlay& play, double time_s) {
  return double(framePosition(clip, play, time_s) / clip.frames_per_second);
}

double fadeWeight(const InstancePlayback& playback, double time_s) {
  if (!playback.fade) return 0.0;
  const ClipFade& f = *playback.fade;
  return std::clamp((time_s - f.start_s) / f.duration_s, 0.0, 1.0);
}

bool blendsBetweenFrames(const Animation& animation) { return animation.source == "rig"; }

FramePick framePick(const Animation& animation, const InstancePlayback& playback, double time_s) {
  const double w = fadeWeight(playback, time_s);
  FramePick pick;
  if (w > 0.0 && w < 1.0) {
    const ClipFade& f = *playback.fade;
    pick.frame_a = nearestFrame(animation.clips[playback.play.clip], playback.play, time_s);
    pick.frame_b = nearestFrame(animation.clips[f.to.clip], f.to, time_s);
    pick.weight_b = float(w);
    return pick;
  }
  const ClipPlay& play = w >= 1.0 ? playback.fade->to : playback.play;
  const ClipEntry& clip = animation.clips[play.clip];
  const long double p = framePosition(clip, play, time_s);
  const long double below = std::floor(p);
  pick.frame_a = pick.frame_b = atlasFrame(clip, (long long)below);
  if (blendsBetweenFrames(animation)) {
    pick.frame_b = atlasFrame(clip, (long long)below + 1);
    pick.weight_b = pick.frame_a == pick.frame_b ? 0.0f : float(p - below);
  }
  return pick;
}

PosePick posePick(const Animation& animation, const InstancePlayback& playback, double time_s) {
  const double w = fadeWeight(playback, time_s);
  const ClipPlay& a = w >= 1.0 ? playback.fade->to : playback.play;
  PosePick pick;
  pick.clip_a = pick.clip_b = a.clip;
  pick.time_a = pick.time_b = clipTime(animation.clips[a.clip], a, time_s);
  if (w > 0.0 && w < 1.0) {
    const ClipPlay& b = playback.fade->to;
    pick.clip_b = b.clip;
    pick.time_b = clipTime(animation.clips[b.clip], b, time_s);
    pick.weight_b = w;
  }
  return pick;
}

void checkPlayback(const Animation& animation, const InstancePlayback& playback, const std::string& field) {
  auto checkPlay = [&](const ClipPlay& play, const std::string& key) {
    if (play.clip >= animation.clips.size())
      throw InputError(key + ".clip", "clip " + std::to_string(play.clip) + " of " + std::to_string(animation.clips.size()));
    if (!std::isfinite(play.time_offset_s) || !std::isfinite(play.speed) || std::abs(play.speed) > 1000.0)
      throw InputError(key, "time offset and speed must be finite (speed within +-1000)");
  };
  checkPlay(playback.play, field);
  if (playback.fade) {
    checkPlay(playback.fade->to, field + ".fade");
    if (!std::isfinite(playback.fade->start_s) || !(playback.fade->duration_s > 0.0) ||
        !std::isfinite(playback.fade->duration_s))
      throw InputError(field + ".fade", "start must be finite and duration above 0 seconds");
  }
}

}  // namespace boxcast
