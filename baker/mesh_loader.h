// Reads OBJ, PLY, OFF and STL meshes with OpenMesh and checks them before anything is baked.
#pragma once

#include <filesystem>

#include "core/triangle_mesh.h"

namespace boxcast {

// Loads and validates a mesh (polygons are triangulated; corner normals computed). Throws
// InputError naming the file for: a missing or unreadable file, an empty file, a file OpenMesh
// cannot parse, an unknown extension, no triangles, NaN/Inf coordinates, or zero extent.
TriangleMesh loadMesh(const std::filesystem::path& path);

}  // namespace boxcast
