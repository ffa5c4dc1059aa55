// Reads a mesh in any format of asset_formats.h and checks it before anything is baked: OBJ, PLY,
// OFF and STL with OpenMesh (after the checks of format_checks.h), the others with assimp
// (asset_import.h).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/triangle_mesh.h"

namespace boxcast {

class AssetScene;

// Loads and validates a mesh (polygons are triangulated; corner normals computed). Throws
// InputError naming the file for: a missing or unreadable file, an empty file, a file OpenMesh
// cannot parse, an unknown extension, no triangles, NaN/Inf coordinates, or zero extent.
// An open mesh only warns (one line naming the file): the bake goes on.
// An OBJ's missing texture warns and the mesh takes its material's colour; `strict` makes it an
// InputError instead (readObjSurface).
TriangleMesh loadMesh(const std::filesystem::path& path, bool strict = false);

// loadMesh that keeps an assimp format's reading in `reading` (left empty for the OpenMesh formats),
// so that the rig and the source hash of the same bake take it from there, not from another read.
TriangleMesh loadMesh(const std::filesystem::path& path, bool strict, std::shared_ptr<AssetScene>& reading);

// The checks and the finish every loaded mesh gets, whichever reader read it (and every posed
// frame of a rig): geometry checked (InputError naming `path`), coincident positions welded, a
// closed surface wound inside out turned, corner normals computed. `warnings` false keeps quiet
// about what the first frame already said.
TriangleMesh finishMesh(const std::filesystem::path& path, TriangleMesh mesh, bool warnings = true);

// The files a mesh's bake depends on besides the mesh file itself: an OBJ's material libraries and
// textures (objDependencies), an assimp asset's buffers and textures (assetDependencies); none for
// the other formats. The bake's source hash covers their bytes.
std::vector<std::filesystem::path> meshDependencies(const std::filesystem::path& path);

// Where warnings go (one line each, without a trailing newline); default: stderr. The CLI routes
// them through its progress display so that they never land in the middle of a redrawn bar. Set
// it before loading starts; the handler may be called from several threads at once.
void setMeshWarningHandler(std::function<void(const std::string&)> handler);
// Sends one warning line to that handler (the mesh readers' warnings).
void warnAboutMesh(const std::string& line);

}  // namespace boxcast
