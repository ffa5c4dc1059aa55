// Assets in the formats people exchange (glTF 2.0, FBX, Collada, 3DS, X, 3MF, MD2: asset_formats.h),
// read with assimp: every mesh of the scene placed by its node's transform and merged into one
// triangle mesh, in metres with +Y up, right-handed, with its materials (base colour and albedo
// texture, embedded or beside the file), texture coordinates and vertex colours. Internal to the baker: loadMesh
// (mesh_loader.h) calls it for those formats and then checks and finishes the mesh as it does every
// other.
//
// Axes: glTF is +Y up and right-handed by definition; Collada's <unit> and <up_axis> assimp applies
// in the root node, FBX's axes and units are applied here (assetRootTransform); 3DS (3ds Max, +Z
// up) assimp turns a quarter about X in its root node, and DirectX X (left-handed) it mirrors in Z
// with its faces turned, so both come in +Y up and right-handed, wound outward (test_asset_reading).
// 3DS and X state no unit: their numbers are taken as metres.
//
// An MD2 names its skin in its header, or names none (assimp then says "$texture_dummy.bmp"). Where
// the skin named is not there, or none is named, it is the image beside the model by the skin's
// name in another format (a Quake path's PCX), else by the model's own name (sydney.bmp,
// faerie2.bmp), with a warning that says which it took.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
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

// How many times this process has had assimp read a file (every import's, dependencies' and
// rig's reading): the tests hold one bake of an asset to one.
unsigned long assimpReadCount();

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

// One assimp reading of an asset, shared by everything a bake takes from it: the static mesh
// (importAsset), the rig (importRig), the files it depends on (dependencies()), so that a bake
// reads the file once. Reading runs importAsset's checks first (an MD2's header, a glTF's skins)
// and throws InputError naming the file for what assimp refuses.
class AssetScene {
 public:
  AssetScene(const std::filesystem::path& path, bool strict);
  ~AssetScene();
  AssetScene(const AssetScene&) = delete;
  AssetScene& operator=(const AssetScene&) = delete;

  const std::filesystem::path& path() const;
  bool strict() const;
  const aiScene& scene() const;
  // assetDependencies' answer, from this reading.
  std::vector<std::filesystem::path> dependencies() const;
  // What assimp repaired on its way in, as a warning naming the file (strict: an InputError), said
  // by the first call only: the static import and the rig of one reading say it once.
  void sayRepairs();

  // assimp's importer and scene, and what the flattenings of it share (asset_import.cpp's).
  struct Reading;
  Reading& reading() { return *reading_; }

 private:
  std::unique_ptr<Reading> reading_;
};

// importAsset of a reading: its meshes merged in world space, then its repairs said.
TriangleMesh importAsset(AssetScene& asset);

// What importAsset puts above the scene's root node: an FBX file's axes and units (from its
// metadata), the identity for the other formats.
glm::mat4 assetRootTransform(const std::filesystem::path& path, const aiScene& scene);

// Every mesh of the scene merged into one, as importAsset merges it: the same triangles and corners
// in both spaces (a mirroring node's triangles are rewound by its world transform either way), the
// same materials, uvs and vertex colours. Corner normals are not computed. `placements`, when
// given, receives where each mesh went. Textures are decoded, and their warnings said, by the
// reading's first flattening only; later ones share them.
TriangleMesh flattenAssetScene(AssetScene& asset, MeshSpace space, std::vector<MeshPlacement>* placements = nullptr);

}  // namespace boxcast
