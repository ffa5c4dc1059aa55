// The frames of a rig's clips (core/rig.h) as meshes to bake, and the clip table that finds them
// in the atlas (core/pack.h ClipEntry). Also the one way a pose becomes a mesh, which the ground
// truth (`render --mode mesh` and `--mode raytrace`) shares, so the two never differ in welding
// or normals.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/pack.h"
#include "core/rig.h"

namespace boxcast {

// The bind mesh posed: positions from posedPositions, then finishMesh (welded, normals from the
// posed faces; quiet, the rest pose's load has already warned). InputError naming `source` if
// the pose leaves the geometry unusable (NaN, zero extent).
TriangleMesh posedMesh(const Rig& rig, const LocalPose& pose, const std::filesystem::path& source);

// How long one pass of a looping clip lasts: its duration, for keyed channels (an authored loop
// ends on its first pose); one key interval more for whole-mesh vertex keys (an MD2 run cycle's
// last frame leads back into its first).
double loopPeriod(const Clip& clip);

// The clip's pose at clip time t: samplePose, but a loop of vertex keys past its last key blends
// that key into the first (loopPeriod). The bake and the ground truth both pose through this.
LocalPose sampleClipPose(const Rig& rig, size_t clip, double time_s, bool loop);

// The table entry of `clip` sampled at about `fps` frames a second from `first_frame` on (fps 0:
// the clip's own key rate where it keys whole meshes, else 24). A loop of period p (loopPeriod)
// gets N = round(p * fps) frames (at least 1) played at exactly N / p frames a second, so that
// frame N would be frame 0 and the loop has no seam; a clip that plays once gets
// round(d * fps) + 1 frames, its last at its end. A clip of no duration is one frame.
ClipEntry clipEntryFor(const Clip& clip, int first_frame, double fps, bool loop);

struct RigFrames {
  std::vector<TriangleMesh> meshes;  // every clip's frames, in table order
  Animation animation;               // source "rig", clips; tiles left to the bake
};

// The clips named in `names` (empty: every clip, in the file's order) posed at their frame times,
// those in `once` played once and the others looped, over `threads` workers (0: every core).
// InputError naming --clips for a name the rig lacks, --once for one not baked, and --clips for
// more than `max_frames` frames in all.
RigFrames poseClipFrames(const Rig& rig, const std::filesystem::path& source, const std::vector<std::string>& names,
                         const std::vector<std::string>& once, double fps, int max_frames, unsigned threads = 0);

}  // namespace boxcast
