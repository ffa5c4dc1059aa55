// Assets in the formats people exchange (glTF 2.0, FBX, Collada, 3DS, X, 3MF: asset_formats.h),
// read with assimp: every mesh of the scene placed by its node's transform and merged into one
// triangle mesh, in metres with +Y up, with its materials (base colour and albedo texture, embedded
// or beside the file), texture coordinates and vertex colours. Internal to the baker: loadMesh
// (mesh_loader.h) calls it for those formats and then checks and finishes the mesh as it does every
// other.
#pragma once

#include <filesystem>
#include <vector>

#include "core/triangle_mesh.h"

namespace boxcast {

// Reads `path` (checked to exist and be non-empty). Throws InputError naming the file for what
// assimp refuses and for what it lets through that a bake cannot use: indices past the vertex
// count, a node hierarchy that loops, no triangles. A texture that is missing warns (strict: an
// InputError) and its material keeps its base colour, as for OBJ. Corner normals are not computed.
TriangleMesh importAsset(const std::filesystem::path& path, bool strict);

// Every file the import reads besides `path` itself: buffers (.bin), textures, material files, in
// the order first read (the bake's source hash covers their bytes, so that editing a texture
// re-bakes). Textures that do not exist are listed too.
std::vector<std::filesystem::path> assetDependencies(const std::filesystem::path& path);

}  // namespace boxcast
