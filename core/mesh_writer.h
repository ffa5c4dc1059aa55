// Writes a TriangleMesh as Wavefront OBJ (positions and faces), for tests and procedural meshes
// that go through the same file path as a user's mesh.
#pragma once

#include <filesystem>

#include "core/triangle_mesh.h"

namespace boxcast {

void writeObj(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace boxcast
