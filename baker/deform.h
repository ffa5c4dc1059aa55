// Built-in periodic deformations of one mesh into an animation: frame f of N is the rest mesh
// deformed at phase f / N, so frame N is frame 0 again and the loop has no seam.
#pragma once

#include <string>

#include "core/triangle_mesh.h"

namespace boxcast {

enum class Deformation {
  kSwim,    // a travelling sideways wave along the longest axis (a fish's body)
  kFlap,    // the ends of the longest axis beat up and down along the shortest (a bird's wings)
  kWobble,  // the two larger axes squash and stretch in turn, volume roughly kept (a jelly)
  kDart,    // the swim's wave at twice the amplitude: the tail beating hard (a burst of speed)
  kRest,    // the rest mesh held (a bird gliding on spread wings): every frame alike
};

// "swim", "flap", "wobble", "dart" or "rest"; InputError naming --deform otherwise.
Deformation deformationFromName(const std::string& name);
const char* deformationName(Deformation deformation);

// Frame `frame` (any integer; taken modulo frame_count) of the deformed rest mesh, with corner
// normals recomputed and colour kept.
TriangleMesh deformFrame(const TriangleMesh& rest, Deformation deformation, int frame, int frame_count);

}  // namespace boxcast
