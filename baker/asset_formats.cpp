#include "baker/asset_formats.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace boxcast {
namespace {

// The assimp formats are those Debian's assimp 5.2.5 reads that carry triangle meshes and that the
// tests exercise on assimp-testmodels (docs/COMMANDS.md lists them); its readers of point clouds, scenes
// without meshes and game levels are left out.
constexpr std::array kFormats = {
    AssetFormat{".obj", "Wavefront OBJ (with MTL materials)", AssetReader::open_mesh},
    AssetFormat{".ply", "Stanford PLY", AssetReader::open_mesh},
    AssetFormat{".off", "OFF", AssetReader::open_mesh},
    AssetFormat{".stl", "STL", AssetReader::open_mesh},
    AssetFormat{".gltf", "glTF 2.0", AssetReader::assimp},
    AssetFormat{".glb", "glTF 2.0 (binary)", AssetReader::assimp},
    AssetFormat{".fbx", "FBX", AssetReader::assimp},
    AssetFormat{".dae", "Collada", AssetReader::assimp},
    AssetFormat{".zae", "Collada (zipped)", AssetReader::assimp},
    AssetFormat{".3ds", "3D Studio", AssetReader::assimp},
    AssetFormat{".x", "DirectX X", AssetReader::assimp},
    AssetFormat{".3mf", "3MF", AssetReader::assimp},
    AssetFormat{".md2", "Quake II MD2", AssetReader::assimp},  // a static bake is its first frame
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

}  // namespace

std::span<const AssetFormat> assetFormats() { return kFormats; }

const AssetFormat* assetFormatOf(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  for (const AssetFormat& f : kFormats)
    if (ext == f.extension) return &f;
  return nullptr;
}

std::string assetFormatList() {
  std::string out;
  for (const AssetFormat& f : kFormats) {
    if (!out.empty()) out += ", ";
    out += std::string(f.name) + " (" + f.extension + ")";
  }
  return out;
}

}  // namespace boxcast
