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

// The table entry of `clip` sampled at about `fps` frames a second from `first_frame` on. A loop
// of duration d gets N = round(d * fps) frames (at least 1) played at exactly N / d frames a
// second, so that frame N would be frame 0 and the loop has no seam; a clip of no duration is one
// frame.
ClipEntry clipEntryFor(const Clip& clip, int first_frame, double fps);

struct RigFrames {
  std::vector<TriangleMesh> meshes;  // every clip's frames, in table order
  Animation animation;               // source "rig", clips; tiles left to the bake
};

// The clips named in `names` (empty: every clip, in the file's order) posed at their frame times,
// over `threads` workers (0: every core). InputError naming --clips for a name the rig lacks, and
// for more than `max_frames` frames in all.
RigFrames poseClipFrames(const Rig& rig, const std::filesystem::path& source, const std::vector<std::string>& names,
                         double fps, int max_frames, unsigned threads = 0);

}  // namespace boxcast
