#include "baker/obj_materials.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>


#include "baker/mesh_loader.h"
#include "core/image_codec.h"
#include "core/input_error.h"
#include "core/png_check.h"

namespace boxcast {
namespace fs = std::filesystem;

namespace {

struct Material {
  std::string name;
  glm::vec3 kd{kDefaultAlbedo};
  bool has_kd = false;
  std::string map_kd;
  fs::path library;  // the MTL that names map_kd
};

std::string restOfLine(std::istringstream& in) {
  std::string rest;
  std::getline(in, rest);
  const size_t start = rest.find_first_not_of(" \t");
  const size_t end = rest.find_last_not_of(" \t\r");
  return start == std::string::npos ? "" : rest.substr(start, end - start + 1);
}

std::string textureName(std::istringstream& words);

void readMtl(const fs::path& path, std::map<std::string, Material>& materials) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "material library named by the OBJ cannot be read");
  Material* current = nullptr;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "newmtl") {
      const std::string name = restOfLine(words);
      current = &materials[name];
      current->name = name;
    } else if (current && key == "Kd") {
      glm::vec3 kd;
      if (words >> kd.x >> kd.y >> kd.z) current->kd = glm::clamp(kd, 0.0f, 1.0f), current->has_kd = true;
    } else if (current && key == "map_Kd") {
      current->map_kd = assetPath(path.parent_path(), textureName(words)).string();
      current->library = path;
    }
  }
}

// The diffuse texture of a map_Kd line: options (-s, -o, ...) come before the file name, so the
// name is the last word.
std::string textureName(std::istringstream& words) {
  std::string name = restOfLine(words);
  const size_t space = name.find_last_of(" \t");
  return space == std::string::npos ? name : name.substr(space + 1);
}

}  // namespace

// A file an OBJ or MTL names, as exporters write them: Windows separators (`map_Kd .\tex.jpg`,
// `mtllib ..\mats\a.mtl`) work as '/', and a path that only held on the exporter's machine
// (`C:\Users\me\tex.jpg`) falls back to its file name beside the naming file, as Blender and
// assimp resolve it. Where neither exists, the path as written (a missing file names it).
static std::string lowerCase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

fs::path assetPath(const fs::path& folder, std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  const fs::path as_written = folder / name;
  std::error_code error;
  if (fs::exists(as_written, error)) return as_written.lexically_normal();
  const fs::path beside = folder / fs::path(name).filename();
  if (!fs::path(name).filename().empty() && fs::exists(beside, error)) return beside;
  // Names written on a case-insensitive file system (`TEST.PNG` for test.png): the one file beside
  // that matches but for case.
  const std::string wanted = lowerCase(fs::path(name).filename().string());
  if (!wanted.empty())
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, error))
      if (lowerCase(entry.path().filename().string()) == wanted) return entry.path();
  return as_written.lexically_normal();
}


std::vector<fs::path> objDependencies(const fs::path& obj_path) {
  std::vector<fs::path> files;
  std::ifstream obj(obj_path);
  for (std::string line; std::getline(obj, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key != "mtllib") continue;
    const fs::path mtl = assetPath(obj_path.parent_path(), restOfLine(words));
    files.push_back(mtl);
    std::ifstream in(mtl);
    for (std::string mtl_line; std::getline(in, mtl_line);) {
      std::istringstream mtl_words(mtl_line);
      std::string mtl_key;
      mtl_words >> mtl_key;
      if (mtl_key == "map_Kd") files.push_back(assetPath(mtl.parent_path(), textureName(mtl_words)));
    }
  }
  return files;
}

std::shared_ptr<const AlbedoImage> readAlbedoImage(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw InputError(path, "texture named by the material library is missing");
  checkPngStructure(path);
  const std::unique_ptr<ImageReader> in = openImage(path, "cannot read texture");
  const ImageFormat& spec = in->format();
  if (spec.width < 1 || spec.height < 1 || spec.width > 16384 || spec.height > 16384 || spec.channels < 1)
    throw InputError(path, "texture size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " refused");
  const int channels = std::min(spec.channels, 3);
  std::vector<float> pixels(static_cast<size_t>(spec.width) * spec.height * channels);
  readImagePixels(*in, path, channels, pixels.data(), "cannot read texture pixels (corrupt?)");
  auto image = std::make_shared<AlbedoImage>();
  image->width = spec.width;
  image->height = spec.height;
  const size_t texels = static_cast<size_t>(spec.width) * spec.height;
  image->rgba8.resize(4 * texels);
  // Grey images fill all three channels; alpha is not read (an impostor is opaque).
  for (size_t p = 0; p < texels; ++p) {
    for (int c = 0; c < 3; ++c)
      image->rgba8[4 * p + c] =
          uint8_t(std::lround(std::clamp(pixels[p * channels + std::min(c, channels - 1)], 0.0f, 1.0f) * 255.0f));
    image->rgba8[4 * p + 3] = 255;
  }
  return image;
}

std::optional<ObjSurface> readObjSurface(const fs::path& obj_path, bool strict) {
  std::ifstream in(obj_path);
  std::set<std::string> missing_textures;  // each warned about once
  std::map<std::string, Material> materials;
  // Each material the faces use, by its MTL entry (nullptr: the default), as its index in
  // surface.materials; and each texture read once, shared by every material that names its file
  // (the GPU uploads a shared image once).
  std::map<const Material*, uint32_t> used;
  std::map<std::string, std::shared_ptr<const AlbedoImage>> textures;
  std::vector<glm::vec2> uvs;
  ObjSurface surface;
  const Material* current = nullptr;
  constexpr uint32_t kNotYet = UINT32_MAX;
  uint32_t current_index = kNotYet;  // made at the first face that uses `current`
  bool any_material = false, any_uv = false;

  auto materialIndex = [&](const Material* material) {
    if (const auto found = used.find(material); found != used.end()) return found->second;
    SurfaceMaterial made;
    made.name = material ? material->name : "default";
    std::error_code error;
    const bool named = material && !material->map_kd.empty();
    const bool missing = named && !fs::is_regular_file(material->map_kd, error);
    if (missing && strict) {
      throw InputError(material->map_kd, "texture named by " + material->library.filename().string() +
                                             " is missing (--strict)");
    } else if (missing) {
      // What Blender and assimp do: the mesh still bakes, coloured by the material's Kd.
      if (missing_textures.insert(material->map_kd).second)
        warnAboutMesh("boxcast: WARNING: " + material->map_kd + ": texture named by " +
                      material->library.filename().string() +
                      " is missing; baking with the material's colour (--strict refuses)");
    } else if (named) {
      std::shared_ptr<const AlbedoImage>& texture = textures[material->map_kd];
      if (!texture) texture = readAlbedoImage(material->map_kd);
      made.texture = texture;
    }
    surface.materials.push_back(std::move(made));
    return used[material] = static_cast<uint32_t>(surface.materials.size() - 1);
  };

  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "mtllib") {
      readMtl(assetPath(obj_path.parent_path(), restOfLine(words)), materials);
    } else if (key == "usemtl") {
      const auto found = materials.find(restOfLine(words));
      current = found == materials.end() ? nullptr : &found->second;
      current_index = kNotYet;
      any_material = any_material || current;
    } else if (key == "vt") {
      glm::vec2 uv(0.0f);
      words >> uv.x >> uv.y;
      uvs.push_back(uv);
    } else if (key == "f") {
      if (current_index == kNotYet) current_index = materialIndex(current);
      std::vector<glm::vec2> face_uvs;
      for (std::string corner; words >> corner;) {
        glm::vec2 uv(0.0f);
        const size_t slash = corner.find('/');
        if (slash != std::string::npos && slash + 1 < corner.size() && corner[slash + 1] != '/') {
          long index = std::strtol(corner.c_str() + slash + 1, nullptr, 10);
          if (index < 0) index += static_cast<long>(uvs.size()) + 1;
          if (index >= 1 && index <= static_cast<long>(uvs.size())) uv = uvs[index - 1], any_uv = true;
        }
        face_uvs.push_back(uv);
      }
      const bool kd = current && current->has_kd;
      surface.has_colour = surface.has_colour || kd;
      surface.face_colors.push_back(kd ? current->kd : glm::vec3(kDefaultAlbedo));
      surface.face_materials.push_back(current_index);
      surface.corner_uvs.push_back(std::move(face_uvs));
    }
  }
  if (!any_material && !any_uv) return std::nullopt;
  if (!any_uv)
    for (SurfaceMaterial& material : surface.materials) material.texture.reset();
  return surface;
}

}  // namespace boxcast
