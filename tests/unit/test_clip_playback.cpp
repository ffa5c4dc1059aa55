// Clip playback (core/clip_playback.h): the frame an instance shows is exact over long runs, a
// clip's offset, speed, loop and fade give the frames and weights worked out by hand, and the
// ground truth's pose pick agrees with the impostor's frames.
#include <cmath>

#include <gtest/gtest.h>

#include "animation.h"
#include "core/clip_playback.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

Animation oneLoop(int frames, double fps, const std::string& source = "deform swim") {
  Animation a;
  a.source = source;
  a.frame_count = frames;
  a.clips.push_back({"loop", 0, frames, fps, true});
  return a;
}

// floor((T + phase) * fps) mod n in exact arithmetic.
long long exactFrame(long double t, long double phase, int n, int fps) {
  const long long frames = (long long)std::floor((t + phase) * fps);
  return ((frames % n) + n) % n;
}

InstancePlayback at(double offset, double speed = 1.0, uint32_t clip = 0) {
  InstancePlayback p;
  p.play = {clip, offset, speed};
  return p;
}

TEST(ClipPlayback, FrameAtAMillionSecondsAndBeyondIsExact) {
  // Whole seconds up to 2^31 - 1 with binary fractions and phases: the product is exact, and the
  // reduction is made in frames, so even a time on a frame boundary lands on that frame.
  const int wholes[] = {0, 1, 59, 86399, 1000000, 1000001, 16777217, 2147483647};
  const double fractions[] = {0.0, 0.25, 0.5, 0.96875};
  const double phases[] = {0.0, 0.5, -0.75, 3.125, -1000.5};
  const int counts[] = {1, 7, 24, 64, 1000};
  const int rates[] = {1, 24, 30, 60};
  int checked = 0;
  for (const int w : wholes)
    for (const double f : fractions)
      for (const double p : phases)
        for (const int n : counts)
          for (const int fps : rates) {
            const FramePick pick = framePick(oneLoop(n, fps), at(p), double(w) + f);
            ASSERT_EQ(pick.frame_a, uint32_t(exactFrame((long double)w + f, p, n, fps)))
                << "T = " << w << " + " << f << ", phase " << p << ", " << n << " frames at " << fps;
            ASSERT_EQ(pick.weight_b, 0.0f);  // a deformation's frames are shown as they are
            ++checked;
          }
  EXPECT_EQ(checked, 8 * 4 * 5 * 5 * 4);
}

TEST(ClipPlayback, DoesNotDriftAfterDaysMonthsAndYears) {
  for (const double t0 : {0.0, 1e6, 3600.0 * 24 * 30, 3600.0 * 24 * 365 * 10})
    for (int k = 0; k < 500; ++k) {
      const double t = t0 + k * 0.0173;
      for (double phase : {0.0, 0.37, 2.5, -1.25}) {
        const long long want = exactFrame(t, phase, 12, 24);
        const long double x = ((long double)t + phase) * 24;
        const uint32_t got = framePick(oneLoop(12, 24), at(phase), t).frame_a;
        if (std::abs(x - std::round(x)) > 1e-6L) {
          EXPECT_EQ(got, uint32_t(want)) << "t=" << t;
        }
        EXPECT_LT(got, 12u);
      }
    }
}

TEST(ClipPlayback, ARigBlendsNeighbouringFramesAndWrapsTheLoop) {
  Animation a = oneLoop(8, 4.0, "rig");  // 2 s loop
  // 0.3 s at 4 fps: frame 1.2 -> frames 1 and 2, 0.2 of the second.
  FramePick p = framePick(a, at(0.0), 0.3);
  EXPECT_EQ(p.frame_a, 1u);
  EXPECT_EQ(p.frame_b, 2u);
  EXPECT_NEAR(p.weight_b, 0.2f, 1e-6f);
  // 1.875 s: frame 7.5 -> 7 and 0 (the loop's frame after its last is its first).
  p = framePick(a, at(0.0), 1.875);
  EXPECT_EQ(p.frame_a, 7u);
  EXPECT_EQ(p.frame_b, 0u);
  EXPECT_NEAR(p.weight_b, 0.5f, 1e-6f);
  // Offset and speed: (1 + 0.5) * 2 = 3 s -> 1 s into the loop -> frame 4 exactly.
  p = framePick(a, at(0.5, 2.0), 1.0);
  EXPECT_EQ(p.frame_a, 4u);
  EXPECT_EQ(p.weight_b, 0.0f);
  // Backwards: -0.3 s -> 1.7 s -> frame 6.8.
  p = framePick(a, at(0.0, -1.0), 0.3);
  EXPECT_EQ(p.frame_a, 6u);
  EXPECT_EQ(p.frame_b, 7u);
  EXPECT_NEAR(p.weight_b, 0.8f, 1e-5f);
  EXPECT_NEAR(clipTime(a.clips[0], {0, 0.0, -1.0}, 0.3), 1.7, 1e-12);
}

TEST(ClipPlayback, AClipThatDoesNotLoopHoldsItsEnds) {
  Animation a;
  a.source = "rig";
  a.frame_count = 10;
  a.clips.push_back({"idle", 0, 4, 4.0, true});
  a.clips.push_back({"jump", 4, 6, 10.0, false});  // 0.5 s, frames 4..9
  EXPECT_DOUBLE_EQ(a.clips[1].duration_s(), 0.5);
  FramePick p = framePick(a, at(0.0, 1.0, 1), 2.0);
  EXPECT_EQ(p.frame_a, 9u);
  EXPECT_EQ(p.weight_b, 0.0f);
  p = framePick(a, at(-1.0, 1.0, 1), 0.0);
  EXPECT_EQ(p.frame_a, 4u);
  p = framePick(a, at(0.0, 1.0, 1), 0.25);  // frame 2.5 of the clip
  EXPECT_EQ(p.frame_a, 6u);
  EXPECT_EQ(p.frame_b, 7u);
  EXPECT_NEAR(p.weight_b, 0.5f, 1e-6f);
  EXPECT_DOUBLE_EQ(clipTime(a.clips[1], {1, 0.0, 1.0}, 9.0), 0.5);
}

TEST(ClipPlayback, AFadeWeighsItsTargetLinearlyAndThenPlaysIt) {
  Animation a;
  a.source = "rig";
  a.frame_count = 12;
  a.clips.push_back({"walk", 0, 8, 8.0, true});  // 1 s
  a.clips.push_back({"run", 8, 4, 8.0, true});   // 0.5 s
  InstancePlayback p = at(0.0);
  p.fade = ClipFade{{1, 0.0, 1.0}, 2.0, 0.5};
  EXPECT_EQ(fadeWeight(p, 1.9), 0.0);
  EXPECT_DOUBLE_EQ(fadeWeight(p, 2.125), 0.25);
  EXPECT_EQ(fadeWeight(p, 3.0), 1.0);
  // Before: walk alone, blended between its frames.
  FramePick f = framePick(a, p, 1.0625);  // walk frame 0.5
  EXPECT_EQ(f.frame_a, 0u);
  EXPECT_EQ(f.frame_b, 1u);
  // During: walk's nearer frame and run's, at the fade's weight. 2.125 s: walk frame 1.0, run 1.0.
  f = framePick(a, p, 2.125);
  EXPECT_EQ(f.frame_a, 1u);
  EXPECT_EQ(f.frame_b, 9u);
  EXPECT_NEAR(f.weight_b, 0.25f, 1e-6f);
  const PosePick pose = posePick(a, p, 2.125);
  EXPECT_EQ(pose.clip_a, 0u);
  EXPECT_EQ(pose.clip_b, 1u);
  EXPECT_NEAR(pose.time_a, 0.125, 1e-12);
  EXPECT_NEAR(pose.time_b, 0.125, 1e-12);
  EXPECT_NEAR(pose.weight_b, 0.25, 1e-12);
  // After: run alone, from its own offset.
  f = framePick(a, p, 2.6875);  // run at 2.6875 s: 0.1875 s into its loop = frame 1.5
  EXPECT_EQ(f.frame_a, 9u);
  EXPECT_EQ(f.frame_b, 10u);
  EXPECT_NEAR(f.weight_b, 0.5f, 1e-6f);
  EXPECT_EQ(posePick(a, p, 2.6875).clip_a, 1u);
  EXPECT_EQ(posePick(a, p, 2.6875).weight_b, 0.0);
}

TEST(ClipPlayback, ABadPlaybackIsRefusedNamingTheField) {
  const Animation a = oneLoop(4, 24, "rig");
  EXPECT_THROW(checkPlayback(a, at(0.0, 1.0, 1), "instances[0]"), InputError);
  EXPECT_THROW(checkPlayback(a, at(std::nan(""), 1.0), "instances[0]"), InputError);
  InstancePlayback fade = at(0.0);
  fade.fade = ClipFade{{0, 0.0, 1.0}, 0.0, 0.0};
  try {
    checkPlayback(a, fade, "instances[0]");
    FAIL() << "a fade of no duration was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("instances[0].fade"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(checkPlayback(a, at(3.0, -2.0), "instances[0]"));
}

// The shader's choice between the two frames: b for a share of the pixels as near the weight as
// the dither pattern resolves, stable for a pixel while the weight holds.
TEST(ClipPlayback, TheDitherShowsFrameBOnItsShareOfThePixels) {
  for (const float w : {0.0f, 0.1f, 0.25f, 0.5f, 0.9f, 1.0f}) {
    const uint32_t share = uint32_t(std::lround(w * double(shader::kPoseWeightOne)));
    const glm::uvec4 pose(3u, 7u, share, 0u);
    int b = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const int f = shader::animationPoseFrame(pose, glm::vec2(x + 0.5f, y + 0.5f));
        ASSERT_TRUE(f == 3 || f == 7);
        b += f == 7;
      }
    EXPECT_NEAR(double(b) / 4096.0, w, 0.01) << w;
  }
}

}  // namespace
}  // namespace boxcast
