// What an instance of an animated pack shows at a scene time: its clip, played from a time offset
// at a speed, and optionally fading into another clip over a span of seconds.
//
// Both the impostor and the ground truth read it from here, so they can never disagree on which
// pose an instance holds: the impostor gets the two atlas frames nearest that pose and the share
// of the second (framePick, on the CPU in double precision, every frame), the posed mesh gets the
// clip times and the fade's weight (posePick). Doing it on the CPU keeps speeds, offsets, fades
// and simulations' choices free of the float time a shader would have to carry.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/pack.h"

namespace boxcast {

// One clip played: clip time = (scene time + time_offset_s) * speed, wrapped (a loop) or held at
// its ends.
struct ClipPlay {
  uint32_t clip = 0;  // index into Animation::clips
  double time_offset_s = 0.0;
  double speed = 1.0;
};

// From `from` to `to` over [start_s, start_s + duration_s) of scene time: the weight of `to`
// rises linearly from 0 to 1 (smoothstep would hide where a fade starts; linear is what the
// error-over-the-fade report measures).
struct ClipFade {
  ClipPlay to;
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct InstancePlayback {
  ClipPlay play;
  std::optional<ClipFade> fade;
};

// The clip's time (seconds, in [0, duration]) at scene time `time_s`.
double clipTime(const ClipEntry& clip, const ClipPlay& play, double time_s);

// The weight of the fade's target at `time_s` (0 before, 1 after; no fade: 0).
double fadeWeight(const InstancePlayback& playback, double time_s);

// Whether the impostor blends neighbouring frames: a rig's clips (Animation::source "rig") pose
// at any time, so their ground truth is the pose between frames; a deformation's or a sequence's
// frames are all there is, and each is shown as it is.
bool blendsBetweenFrames(const Animation& animation);

// The impostor's choice: atlas frames a and b and b's share (0..1). Outside a fade, the two
// frames around the clip time and the fraction between them (blendsBetweenFrames; else frame a,
// the one below, alone); during a fade, each clip's nearer frame and the fade's weight; after
// it, the target clip as outside a fade.
struct FramePick {
  uint32_t frame_a = 0, frame_b = 0;
  float weight_b = 0.0f;
};
FramePick framePick(const Animation& animation, const InstancePlayback& playback, double time_s);

// The ground truth's pose: clip a at time_a blended with clip b at time_b by weight_b (no fade:
// b = a, weight 0).
struct PosePick {
  uint32_t clip_a = 0, clip_b = 0;
  double time_a = 0.0, time_b = 0.0;
  double weight_b = 0.0;
};
PosePick posePick(const Animation& animation, const InstancePlayback& playback, double time_s);

// Throws InputError naming `field` when a playback names a clip the animation lacks, or a speed
// or fade that is not finite (a fade's duration must be > 0).
void checkPlayback(const Animation& animation, const InstancePlayback& playback, const std::string& field);

}  // namespace boxcast
