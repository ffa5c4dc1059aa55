// Surface colour of an OBJ file that OpenMesh's reader does not hand over per corner: texture
// coordinates (vt), materials (usemtl / mtllib) with their diffuse colour (Kd) and diffuse texture
// (map_Kd, read with OpenImageIO). Read by a second pass over the file, face by face in the same
// order as the geometry.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "core/triangle_mesh.h"

namespace boxcast {

struct ObjSurface {
  // Per face line, in file order: its material's Kd (sRGB, as MTL stores it; kDefaultAlbedo grey
  // where the material gives none), its material (an index into `materials`), and per corner
  // (same order as the face's vertices) its uv.
  std::vector<glm::vec3> face_colors;
  std::vector<uint32_t> face_materials;
  std::vector<std::vector<glm::vec2>> corner_uvs;
  // The materials the faces use, in order of first use ("default" for faces before any usemtl or
  // after one naming no material), each with its own map_Kd where it has one that exists (no
  // texture at all where the file has no uvs). Their base colour stays white: a texture replaces Kd
  // (as MTL readers take it), and an untextured face's Kd is its face colour.
  std::vector<SurfaceMaterial> materials;
  bool has_colour = false;  // some face's material gave a Kd

  bool textured() const {
    for (const SurfaceMaterial& material : materials)
      if (material.texture) return true;
    return false;
  }
};

// Reads the colour of `obj_path`. Paths in `mtllib` and `map_Kd` may use Windows separators, and
// a path from the exporter's machine falls back to its file name beside the naming file. A
// missing or unreadable MTL file and an unreadable texture are InputErrors naming that file; a
// missing texture is a warning naming it (the faces take the material's Kd), or with `strict`
// an InputError.
std::optional<ObjSurface> readObjSurface(const std::filesystem::path& obj_path, bool strict = false);

// The files an OBJ's colour depends on besides itself: every material library it names and every
// diffuse texture those name, in file order (the bake's source hash covers their bytes, so editing
// a texture re-bakes). Files that do not exist are listed too (the bake then fails naming them).
std::vector<std::filesystem::path> objDependencies(const std::filesystem::path& obj_path);

// A file an OBJ, MTL or other asset names, as exporters write them: Windows separators
// (`map_Kd .\tex.jpg`, `mtllib ..\mats\a.mtl`) work as '/', and a path that only held on the
// exporter's machine (`C:\Users\me\tex.jpg`) falls back to its file name beside the naming file,
// matched without regard to case where it must be (`TEST.PNG` for test.png), as Blender and
// assimp resolve it. Where neither exists, the path as written (a missing file names it).
std::filesystem::path assetPath(const std::filesystem::path& folder, std::string name);

// Reads an RGB(A) image as albedo; throws InputError naming `path` when it is missing or corrupt.
std::shared_ptr<const AlbedoImage> readAlbedoImage(const std::filesystem::path& path);

}  // namespace boxcast
