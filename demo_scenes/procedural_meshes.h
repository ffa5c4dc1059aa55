// The meshes that scene files and the demos name "procedural:NAME": sphere, cube, torus,
// asteroid:K (the ring's kinds), crystal:K (demo crystals), fish_slender, fish_deep and bird (the
// flock's species). A pack
// baked from one records that name as its source mesh, so the mesh can be made again wherever the
// pack's ground truth is drawn (`render SCENE --mode mesh`).
#pragma once

#include <optional>
#include <string>

#include "core/triangle_mesh.h"

namespace boxcast {

inline constexpr const char* kProceduralPrefix = "procedural:";

// The mesh `source` names; nullopt when it does not start with kProceduralPrefix. A name after
// the prefix that is none of the above throws InputError naming it.
std::optional<TriangleMesh> proceduralMesh(const std::string& source);

}  // namespace boxcast
