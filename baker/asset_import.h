// Assets in the formats people exchange (glTF 2.0, FBX, Collada, 3DS, X, 3MF, MD2: asset_formats.h),
// read with assimp: every mesh of the scene placed by its node's transform and merged into one
// triangle mesh, in metres with +Y up, with its materials (base colour and albedo texture, embedded
// or beside the file), texture coordinates and vertex colours. Internal to the baker: loadMesh
// (mesh_loader.h) calls it for those formats and then checks and finishes the mesh as it does every
// other.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "core/triangle_mesh.h"

struct aiMesh;
struct aiNode;
struct aiScene;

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

// The pieces of importAsset that the rig import (rig_import.h) shares, so that its bind mesh is the
// static import's mesh vertex for vertex.

// Reads `path` as importAsset does (the same assimp flags and checks) and shows the scene to `use`;
// after `use` returns, what assimp repaired is said as a warning naming the file (strict: an
// InputError).
void readAssetScene(const std::filesystem::path& path, bool strict, const std::function<void(const aiScene&)>& use);

// What importAsset puts above the scene's root node: an FBX file's axes and units (from its
// metadata), the identity for the other formats.
glm::mat4 assetRootTransform(const std::filesystem::path& path, const aiScene& scene);

// One mesh placed by one node: its vertices are the flattened mesh's first_vertex onwards, in the
// mesh's own order (a mesh that several nodes place is there once per node).
struct MeshPlacement {
  const aiNode* node = nullptr;
  const aiMesh* mesh = nullptr;
  uint32_t first_vertex = 0;
};

// Where the flattened mesh's positions are: placed by each node's transform up to the root and
// assetRootTransform (importAsset's), or left in each mesh's own space for a rig to place.
enum class MeshSpace { world, local };

// Every mesh of the scene merged into one, as importAsset merges it: the same triangles and corners
// in both spaces (a mirroring node's triangles are rewound by its world transform either way), the
// same materials, uvs and vertex colours. Corner normals are not computed. `placements`, when
// given, receives where each mesh went.
TriangleMesh flattenAssetScene(const std::filesystem::path& path, const aiScene& scene, bool strict, MeshSpace space,
                               std::vector<MeshPlacement>* placements = nullptr);

}  // namespace boxcast
