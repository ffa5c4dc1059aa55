// The assimp path of the loader. assimp reads the file; everything it hands over is checked here
// before it reaches the baker, because its readers let through what a bake cannot use (an index
// past the vertex count, a node hierarchy that refers to itself), and the checks name the file.
#include "baker/asset_import.h"

#include <assimp/DefaultLogger.hpp>
#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/IOStream.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include "baker/format_checks.h"
#include "baker/gltf_skin_check.h"
#include "baker/md2_frames.h"
#include "baker/mesh_loader.h"
#include "baker/obj_materials.h"
#include "core/input_error.h"

namespace boxcast {
namespace fs = std::filesystem;
namespace {

// Node hierarchies deeper than this are refused: a real scene is a few dozen levels deep, and a
// loop (glTF2/RecursiveNodes) would otherwise recurse until the stack ends.
constexpr int kMaxNodeDepth = 256;

// assimp's file system, remembering what it opened: the source hash covers every file the asset
// is made of (assetDependencies).
class RecordingIOSystem : public Assimp::DefaultIOSystem {
 public:
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    Assimp::IOStream* stream = DefaultIOSystem::Open(file, mode);
    if (stream) opened.push_back(fs::path(file).lexically_normal());
    return stream;
  }
  std::vector<fs::path> opened;
};

// What assimp logs while reading: its first error, so that a refusal can say more than "failed",
// and its warnings, which are what it repaired or dropped on its way (an index past the vertex
// count, an array of the wrong length), so that the bake says so instead of baking it silently.
class ImportLog : public Assimp::LogStream {
 public:
  explicit ImportLog(std::vector<std::string>& lines) : lines_(lines) {}
  void write(const char* message) override {
    std::string line(message);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (std::find(lines_.begin(), lines_.end(), line) == lines_.end()) lines_.push_back(line);
  }

 private:
  std::vector<std::string>& lines_;
};

// assimp's logger is one per process: imports take turns (a batch bake loads meshes in parallel).
std::mutex& importMutex() {
  static std::mutex mutex;
  return mutex;
}

std::atomic<unsigned long>& readCount() {
  static std::atomic<unsigned long> count{0};
  return count;
}

struct ImportedScene {
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  RecordingIOSystem* io = nullptr;  // owned by the importer
  std::vector<std::string> errors, warnings;  // assimp's, in the order logged
};

// assimp's message, without its "Error, T0: " or "Warn,  T0: " prefix.
std::string assimpReason(const std::string& message) {
  std::string m = message;
  const size_t at = m.find(": ");
  if ((m.rfind("Error", 0) == 0 || m.rfind("Warn", 0) == 0) && at != std::string::npos) m = m.substr(at + 2);
  return m.empty() ? "assimp could not read it" : m;
}

void readScene(const fs::path& path, unsigned flags, ImportedScene& out) {
  out.io = new RecordingIOSystem;
  out.importer.SetIOHandler(out.io);
  // Points and lines are not surfaces: assimp's SortByPType drops them.
  out.importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  {
    const std::lock_guard<std::mutex> lock(importMutex());
    Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
    Assimp::Logger* logger = Assimp::DefaultLogger::get();
    ImportLog* errors = new ImportLog(out.errors);
    ImportLog* warnings = new ImportLog(out.warnings);
    logger->attachStream(errors, Assimp::Logger::Err);
    logger->attachStream(warnings, Assimp::Logger::Warn);
    ++readCount();
    out.scene = out.importer.ReadFile(path.string(), flags);
    Assimp::DefaultLogger::kill();  // deletes the streams
  }
  const std::string first_error = out.errors.empty() ? "" : out.errors.front();
  if (!out.scene) {
    const std::string reason = out.importer.GetErrorString();
    throw InputError(path, "cannot read as " + lowerExtension(path).substr(1) + ": " +
                               assimpReason(reason.empty() ? first_error : reason));
  }
  if (out.scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw InputError(path, "incomplete scene (assimp: " + assimpReason(first_error) + ")");
  if (!out.scene->mRootNode) throw InputError(path, "no scene nodes");
}

bool isGltfFile(const fs::path& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".gltf" || ext == ".glb";
}

glm::mat4 toGlm(const aiMatrix4x4& m) {
  // assimp's matrices are row-major with the translation in the last column; glm's are columns.
  return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

// FBX states its units and axes in its global settings, which assimp keeps as metadata but does not
// apply: the matrix that takes the file's axes to +Y up, +Z front, +X right (right-handed), in metres.
glm::mat4 fbxAxesAndUnits(const aiScene& scene) {
  const aiMetadata* meta = scene.mMetaData;
  if (!meta) return glm::mat4(1.0f);
  auto integer = [&](const char* key, int fallback) {
    int value = fallback;
    if (!meta->Get(key, value)) {
      // Some files store these as 64-bit or float values.
      double d = 0.0;
      if (meta->Get(key, d)) value = int(d);
    }
    return value;
  };
  const int up = integer("UpAxis", 1), up_sign = integer("UpAxisSign", 1);
  const int front = integer("FrontAxis", 2), front_sign = integer("FrontAxisSign", 1);
  const int coord = integer("CoordAxis", 0), coord_sign = integer("CoordAxisSign", 1);
  glm::mat4 axes(1.0f);
  const bool distinct = up != front && up != coord && front != coord && up >= 0 && up < 3 && front >= 0 &&
                        front < 3 && coord >= 0 && coord < 3;
  if (distinct) {
    // Rows: the file's right, up and front vectors; glm indexes [column][row].
    axes = glm::mat4(0.0f);
    axes[3][3] = 1.0f;
    axes[coord][0] = coord_sign < 0 ? -1.0f : 1.0f;
    axes[up][1] = up_sign < 0 ? -1.0f : 1.0f;
    axes[front][2] = front_sign < 0 ? -1.0f : 1.0f;
  }
  double unit_cm = 1.0;
  float unit_f = 1.0f;
  if (meta->Get("UnitScaleFactor", unit_cm)) {
  } else if (meta->Get("UnitScaleFactor", unit_f)) {
    unit_cm = unit_f;
  }
  if (!(unit_cm > 0.0) || !std::isfinite(unit_cm)) unit_cm = 1.0;
  return glm::scale(glm::mat4(1.0f), glm::vec3(float(unit_cm * 0.01))) * axes;
}

glm::vec3 toGlm(const aiVector3D& v) { return {v.x, v.y, v.z}; }

TextureWrap wrapFrom(int mode) {
  if (mode == aiTextureMapMode_Clamp || mode == aiTextureMapMode_Decal) return TextureWrap::clamp_to_edge;
  if (mode == aiTextureMapMode_Mirror) return TextureWrap::mirrored_repeat;
  return TextureWrap::repeat;
}

// An embedded texture: compressed bytes (PNG, JPEG...) go through the image codec by way of a
// private temporary file; raw texels are BGRA8.
std::shared_ptr<const AlbedoImage> embeddedAlbedo(const fs::path& asset, const aiTexture& texture, int index) {
  const std::string what = "embedded texture " + std::to_string(index);
  if (texture.mHeight == 0) {
    std::string hint(texture.achFormatHint);
    hint.erase(std::remove_if(hint.begin(), hint.end(), [](char c) { return !std::isalnum((unsigned char)c); }),
               hint.end());
    if (hint.empty()) hint = "png";
    // A name no other thread of this process uses: a batch bake loads assets in parallel.
    static std::atomic<unsigned> serial{0};
    const fs::path temp = fs::temp_directory_path() / ("boxcast-texture-" + std::to_string(getpid()) + "-" +
                                                       std::to_string(serial++) + "." + hint);
    {
      std::ofstream out(temp, std::ios::binary);
      out.write(reinterpret_cast<const char*>(texture.pcData), std::streamsize(texture.mWidth));
      if (!out) throw InputError(asset, what + ": cannot write it to " + temp.string());
    }
    try {
      std::shared_ptr<const AlbedoImage> image = readAlbedoImage(temp);
      fs::remove(temp);
      return image;
    } catch (const InputError& e) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      std::string why = e.what();
      if (const size_t at = why.find(": "); at != std::string::npos) why = why.substr(at + 2);
      throw InputError(asset, what + ": " + why);
    }
  }
  if (texture.mWidth > 16384 || texture.mHeight > 16384)
    throw InputError(asset, what + ": size refused");
  auto image = std::make_shared<AlbedoImage>();
  image->width = int(texture.mWidth);
  image->height = int(texture.mHeight);
  image->rgba8.resize(4 * size_t(texture.mWidth) * texture.mHeight);
  for (size_t p = 0; p < size_t(texture.mWidth) * texture.mHeight; ++p) {
    const aiTexel& t = texture.pcData[p];
    image->rgba8[4 * p] = t.r;
    image->rgba8[4 * p + 1] = t.g;
    image->rgba8[4 * p + 2] = t.b;
    image->rgba8[4 * p + 3] = 255;
  }
  return image;
}

// The texture a material colours with: glTF's base colour, else the diffuse texture.
bool albedoTexture(const aiMaterial& material, aiTextureType& type, aiString& name) {
  for (aiTextureType t : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE})
    if (material.GetTextureCount(t) > 0 && material.GetTexture(t, 0, &name) == AI_SUCCESS && name.length > 0) {
      type = t;
      return true;
    }
  return false;
}

// assimp's name for the skin of a Quake MD2 whose header names none (sydney and faerie's).
constexpr const char* kMd2NoSkin = "$texture_dummy.bmp";
// The image files a skin is looked for among, in the order tried.
constexpr std::array<const char*, 5> kSkinExtensions = {".png", ".tga", ".bmp", ".jpg", ".jpeg"};

// Where a texture an asset names lies: embedded ("*N", or a name assimp matches to an embedded
// one), or a file beside the asset (assetPath's rules for exporters' paths). `guess` says how an
// MD2's skin was found where the file does not name one that is there; `file` empty: no texture.
struct TextureSource {
  const aiTexture* embedded = nullptr;
  int embedded_index = -1;
  fs::path file;
  std::string guess;
};

std::string lowerString(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// An image beside `asset` named `stem` (any case) with one of kSkinExtensions, or, with `prefix`,
// the first (by name) whose stem starts with it: Quake tools take the skin beside the model by its
// name (faerie.md2's is faerie2.bmp).
fs::path skinBeside(const fs::path& asset, const std::string& stem, bool prefix) {
  std::vector<fs::path> found[2];  // [0] the stem itself, [1] the stem then more
  std::error_code error;
  const fs::path folder = asset.parent_path().empty() ? fs::path(".") : asset.parent_path();
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    const std::string ext = lowerString(entry.path().extension().string());
    if (!entry.is_regular_file(error) ||
        std::find(kSkinExtensions.begin(), kSkinExtensions.end(), ext) == kSkinExtensions.end())
      continue;
    const std::string name = lowerString(entry.path().stem().string());
    if (name == lowerString(stem)) found[0].push_back(entry.path());
    else if (prefix && name.rfind(lowerString(stem), 0) == 0) found[1].push_back(entry.path());
  }
  auto rank = [](const fs::path& p) {
    const std::string ext = lowerString(p.extension().string());
    return std::find(kSkinExtensions.begin(), kSkinExtensions.end(), ext) - kSkinExtensions.begin();
  };
  std::sort(found[0].begin(), found[0].end(), [&](const fs::path& a, const fs::path& b) { return rank(a) < rank(b); });
  std::sort(found[1].begin(), found[1].end());
  for (const std::vector<fs::path>& list : found)
    if (!list.empty()) return list.front();
  return {};
}

// An MD2's skin where the file names none (assimp's kMd2NoSkin) or names one that is not there (a
// Quake path such as models/players/sydney/sydney.pcx, whose PCX the baker cannot read anyway):
// an image beside the model by the skin's name in another format, else by the model's name.
void guessMd2Skin(const fs::path& asset, const std::string& named, TextureSource& source) {
  const bool none = named == kMd2NoSkin;
  if (!none) {
    std::string portable = named;  // a Windows path's separators as '/'
    std::replace(portable.begin(), portable.end(), '\\', '/');
    const fs::path skin = skinBeside(asset, fs::path(portable).stem().string(), false);
    if (!skin.empty()) {
      source.file = skin;
      source.guess = "its skin " + named + " is missing; took " + skin.filename().string() +
                     " beside it (the same name in another format)";
      return;
    }
  }
  const fs::path skin = skinBeside(asset, asset.stem().string(), true);
  if (skin.empty()) {
    if (none) source.file.clear();  // no skin named, none beside: untextured, as the file says
    return;
  }
  source.file = skin;
  source.guess = (none ? std::string("names no skin") : "its skin " + named + " is missing") + "; took " +
                 skin.filename().string() + " beside it (by the model's name)";
}

TextureSource locateTexture(const fs::path& asset, const aiScene& scene, const aiString& name) {
  TextureSource source;
  const std::string text(name.C_Str());
  const bool md2 = lowerExtension(asset) == ".md2";
  if (md2 && text == kMd2NoSkin) {
    guessMd2Skin(asset, text, source);
    return source;
  }
  const auto [embedded, index] = scene.GetEmbeddedTextureAndIndex(name.C_Str());
  if (embedded) {
    source.embedded = embedded;
    source.embedded_index = index;
    return source;
  }
  if (!text.empty() && text[0] == '*') throw InputError(asset, "names embedded texture " + text + ", which it lacks");
  source.file = assetPath(asset.parent_path(), text);
  std::error_code error;
  if (md2 && !fs::is_regular_file(source.file, error)) guessMd2Skin(asset, text, source);
  return source;
}

// What the flattenings of one reading share: each texture decoded once (by the name its material
// gives), and each warning about a mesh said once.
struct FlattenMemo {
  std::map<std::string, std::shared_ptr<const AlbedoImage>> textures;
  std::set<const aiMesh*> warned_uvs;  // a mesh placed by several nodes, or flattened twice, warns once
};

class SceneFlattener {
 public:
  SceneFlattener(const fs::path& path, const aiScene& scene, bool strict, glm::mat4 root, MeshSpace space,
                 std::vector<MeshPlacement>* placements, FlattenMemo& memo)
      : path_(path), scene_(scene), strict_(strict), gltf_(isGltfFile(path)), space_(space), placements_(placements),
        textures_(memo.textures), warned_uvs_(memo.warned_uvs) {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
      if (!scene.mMeshes[m]) throw InputError(path, "mesh " + std::to_string(m) + " is missing");
    walk(*scene.mRootNode, root, 0);
  }

  TriangleMesh take() {
    if (!any_colour_) {
      mesh_.materials.clear();
      mesh_.triangle_materials.clear();
      mesh_.corner_colors.clear();
    }
    if (!any_vertex_colour_) mesh_.corner_colors.clear();
    if (!any_uv_) mesh_.corner_uvs.clear();
    return std::move(mesh_);
  }

 private:
  void walk(const aiNode& node, const glm::mat4& parent, int depth) {
    if (depth > kMaxNodeDepth)
      throw InputError(path_, "node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels (a loop?)");
    if (!on_path_.insert(&node).second)
      throw InputError(path_, "node '" + std::string(node.mName.C_Str()) + "' is its own ancestor (a loop)");
    const glm::mat4 world = parent * toGlm(node.mTransformation);
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const unsigned m = node.mMeshes[k];
      if (m >= scene_.mNumMeshes)
        throw InputError(path_, "node '" + std::string(node.mName.C_Str()) + "' names mesh " + std::to_string(m) +
                                    " of " + std::to_string(scene_.mNumMeshes));
      append(node, *scene_.mMeshes[m], world);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) {
      if (!node.mChildren[c]) throw InputError(path_, "a node's child is missing");
      walk(*node.mChildren[c], world, depth + 1);
    }
    on_path_.erase(&node);
  }

  void append(const aiNode& node, const aiMesh& source, const glm::mat4& world) {
    if (!(source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) return;
    const std::string name = source.mName.length ? "mesh '" + std::string(source.mName.C_Str()) + "'" : "a mesh";
    if (!source.mVertices && source.mNumVertices > 0) throw InputError(path_, name + " has no vertex positions");
    const uint32_t material = materialIndex(source.mMaterialIndex);
    const SurfaceMaterial* surface = material == kNoMaterial ? nullptr : &mesh_.materials[material];
    const int uv_set = surface ? surface->uv_set : 0;
    const bool uvs = surface && surface->texture && uv_set < AI_MAX_NUMBER_OF_TEXTURECOORDS &&
                     source.mTextureCoords[uv_set];
    if (surface && surface->texture && !uvs && warned_uvs_.insert(&source).second)
      warnAboutMesh("boxcast: WARNING: " + path_.string() + ": " + name + " has no texture coordinates (set " +
                    std::to_string(uv_set) + ") for its texture; it takes its material's base colour");
    const bool colours = source.mColors[0] != nullptr;
    const uint32_t first = uint32_t(mesh_.positions.size());
    const glm::mat4 place = space_ == MeshSpace::world ? world : glm::mat4(1.0f);
    for (unsigned v = 0; v < source.mNumVertices; ++v)
      mesh_.positions.push_back(glm::vec3(place * glm::vec4(toGlm(source.mVertices[v]), 1.0f)));
    if (placements_) placements_->push_back({&node, &source, first});
    // A mirroring transform turns the winding inside out: keep counter-clockwise = outside.
    const bool mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
      const aiFace& face = source.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by a format SortByPType missed
      uint32_t corner[3];
      for (int k = 0; k < 3; ++k) {
        corner[k] = face.mIndices[k];
        if (corner[k] >= source.mNumVertices)
          throw InputError(path_, name + ": face " + std::to_string(f) + " names vertex " + std::to_string(corner[k]) +
                                      " of " + std::to_string(source.mNumVertices));
      }
      if (mirrored) std::swap(corner[1], corner[2]);
      mesh_.triangles.emplace_back(first + corner[0], first + corner[1], first + corner[2]);
      mesh_.triangle_materials.push_back(material == kNoMaterial ? 0 : material);
      for (uint32_t c : corner) {
        if (colours) {
          const aiColor4D& col = source.mColors[0][c];
          // Vertex colours are linear (glTF COLOR_0); corner colours are stored sRGB-encoded.
          mesh_.corner_colors.push_back(linearToSrgb(glm::clamp(glm::vec3(col.r, col.g, col.b), 0.0f, 1.0f)));
          any_colour_ = any_vertex_colour_ = true;
        } else {
          mesh_.corner_colors.push_back(glm::vec3(1.0f));
        }
        if (uvs) {
          const aiVector3D& t = source.mTextureCoords[uv_set][c];
          mesh_.corner_uvs.emplace_back(t.x, t.y);
          any_uv_ = true;
        } else {
          mesh_.corner_uvs.emplace_back(0.0f, 0.0f);
        }
      }
    }
  }

  static constexpr uint32_t kNoMaterial = UINT32_MAX;

  // The mesh's material for the scene's material `index`, made on first use.
  uint32_t materialIndex(unsigned index) {
    if (index >= scene_.mNumMaterials || !scene_.mMaterials[index]) {
      if (scene_.mNumMaterials == 0) return defaultMaterial();
      throw InputError(path_, "a mesh names material " + std::to_string(index) + " of " +
                                  std::to_string(scene_.mNumMaterials));
    }
    if (const auto found = materials_.find(index); found != materials_.end()) return found->second;
    const aiMaterial& source = *scene_.mMaterials[index];
    SurfaceMaterial material;
    material.name = source.GetName().C_Str();
    aiColor4D colour(1.0f, 1.0f, 1.0f, 1.0f);
    bool has_colour = source.Get(AI_MATKEY_BASE_COLOR, colour) == AI_SUCCESS;
    if (!has_colour) has_colour = source.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS;
    material.base_color = glm::clamp(glm::vec3(colour.r, colour.g, colour.b), 0.0f, 1.0f);
    aiTextureType type = aiTextureType_NONE;
    aiString texture_name;
    if (albedoTexture(source, type, texture_name)) {
      int uv_set = 0, wrap_u = aiTextureMapMode_Wrap, wrap_v = aiTextureMapMode_Wrap;
      source.Get(AI_MATKEY_UVWSRC(type, 0), uv_set);
      source.Get(AI_MATKEY_MAPPINGMODE_U(type, 0), wrap_u);
      source.Get(AI_MATKEY_MAPPINGMODE_V(type, 0), wrap_v);
      material.uv_set = std::clamp(uv_set, 0, AI_MAX_NUMBER_OF_TEXTURECOORDS - 1);
      material.wrap_u = wrapFrom(wrap_u);
      material.wrap_v = wrapFrom(wrap_v);
      material.texture = readTexture(texture_name);
      // glTF multiplies its base colour factor with the texture; FBX and Collada colour a surface
      // with the texture in place of the diffuse colour, as their authoring tools show it.
      if (material.texture && !gltf_) material.base_color = glm::vec3(1.0f);
    }
    any_colour_ = any_colour_ || has_colour || material.texture;
    mesh_.materials.push_back(std::move(material));
    const uint32_t made = uint32_t(mesh_.materials.size() - 1);
    materials_[index] = made;
    return made;
  }

  uint32_t defaultMaterial() {
    if (default_material_ == kNoMaterial) {
      SurfaceMaterial grey;
      grey.name = "default";
      grey.base_color = srgbToLinear(glm::vec3(kDefaultAlbedo));
      mesh_.materials.push_back(grey);
      default_material_ = uint32_t(mesh_.materials.size() - 1);
    }
    return default_material_;
  }

  std::shared_ptr<const AlbedoImage> readTexture(const aiString& name) {
    const std::string key(name.C_Str());
    if (const auto found = textures_.find(key); found != textures_.end()) return found->second;
    const TextureSource source = locateTexture(path_, scene_, name);
    std::shared_ptr<const AlbedoImage> image;
    if (source.embedded) {
      image = embeddedAlbedo(path_, *source.embedded, source.embedded_index);
    } else if (source.file.empty()) {
      // An MD2 that names no skin, with none beside it: no texture, not a missing one.
    } else if (!fs::is_regular_file(source.file)) {
      if (strict_) throw InputError(source.file, "texture named by " + path_.string() + " is missing");
      warnAboutMesh("boxcast: WARNING: " + source.file.string() + ": texture named by " + path_.string() +
                    " is missing; its material takes its base colour");
    } else {
      image = readAlbedoImage(source.file);
      if (!source.guess.empty()) warnAboutMesh("boxcast: WARNING: " + path_.string() + ": " + source.guess);
    }
    textures_[key] = image;
    return image;
  }

  const fs::path& path_;
  const aiScene& scene_;
  bool strict_;
  bool gltf_;
  MeshSpace space_;
  std::vector<MeshPlacement>* placements_;
  TriangleMesh mesh_;
  std::set<const aiNode*> on_path_;
  std::map<std::string, std::shared_ptr<const AlbedoImage>>& textures_;
  std::set<const aiMesh*>& warned_uvs_;
  std::map<unsigned, uint32_t> materials_;
  uint32_t default_material_ = kNoMaterial;
  bool any_colour_ = false, any_vertex_colour_ = false, any_uv_ = false;
};

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure;

}  // namespace

glm::mat4 assetRootTransform(const fs::path& path, const aiScene& scene) {
  // glTF is in metres with +Y up by definition; Collada's <unit> and <up_axis> assimp applies to
  // the root node itself; FBX's it leaves in the metadata.
  if (lowerExtension(path) == ".fbx") return fbxAxesAndUnits(scene);
  return glm::mat4(1.0f);
}

struct AssetScene::Reading {
  fs::path path;
  bool strict = false;
  ImportedScene imported;
  FlattenMemo memo;
  bool repairs_said = false;
};

AssetScene::AssetScene(const fs::path& path, bool strict) : reading_(std::make_unique<Reading>()) {
  reading_->path = path;
  reading_->strict = strict;
  // assimp reads one frame of a Quake MD2 (the first); its frames are the rig import's clips.
  // Checked here first: md2_frames.h says why.
  if (lowerExtension(path) == ".md2") readMd2(path);
  // A glTF that assimp would crash on; a file that is not JSON at all is left to assimp to name.
  if (isGltfFile(path)) {
    std::optional<GltfDocument> doc;
    try {
      doc.emplace(path);
    } catch (const InputError&) {
    }
    if (doc) checkGltfSkinsForAssimp(*doc);
  }
  readScene(path, kImportFlags, reading_->imported);
}

AssetScene::~AssetScene() = default;

const fs::path& AssetScene::path() const { return reading_->path; }
bool AssetScene::strict() const { return reading_->strict; }
const aiScene& AssetScene::scene() const { return *reading_->imported.scene; }

void AssetScene::sayRepairs() {
  if (reading_->repairs_said) return;
  reading_->repairs_said = true;
  // What assimp repaired on its way in: said, not baked silently (strict: refused).
  for (const std::string& line : reading_->imported.warnings) {
    if (reading_->strict) throw InputError(path(), "assimp repaired it: " + assimpReason(line));
    warnAboutMesh("boxcast: WARNING: " + path().string() + ": assimp repaired it: " + assimpReason(line));
  }
}

std::vector<fs::path> AssetScene::dependencies() const {
  const aiScene& scene = this->scene();
  std::vector<fs::path> files;
  const fs::path self = path().lexically_normal();
  for (const fs::path& opened : reading_->imported.io->opened)
    if (opened != self && std::find(files.begin(), files.end(), opened) == files.end()) files.push_back(opened);
  for (unsigned m = 0; m < scene.mNumMaterials; ++m) {
    aiTextureType type;
    aiString name;
    if (!scene.mMaterials[m] || !albedoTexture(*scene.mMaterials[m], type, name)) continue;
    const TextureSource source = locateTexture(path(), scene, name);
    if (!source.embedded && !source.file.empty() && std::find(files.begin(), files.end(), source.file) == files.end())
      files.push_back(source.file);
  }
  return files;
}

unsigned long assimpReadCount() { return readCount().load(); }

TriangleMesh flattenAssetScene(AssetScene& asset, MeshSpace space, std::vector<MeshPlacement>* placements) {
  const aiScene& scene = asset.scene();
  if (scene.mNumMeshes == 0)
    throw InputError(asset.path(), "no meshes (a scene of cameras, lights or animation only?)");
  SceneFlattener flattener(asset.path(), scene, asset.strict(), assetRootTransform(asset.path(), scene), space,
                           placements, asset.reading().memo);
  return flattener.take();
}

TriangleMesh importAsset(AssetScene& asset) {
  TriangleMesh mesh = flattenAssetScene(asset, MeshSpace::world);
  asset.sayRepairs();
  return mesh;
}

TriangleMesh importAsset(const fs::path& path, bool strict) {
  AssetScene asset(path, strict);
  return importAsset(asset);
}

std::vector<fs::path> assetDependencies(const fs::path& path) { return AssetScene(path, false).dependencies(); }

}  // namespace boxcast
