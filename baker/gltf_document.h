// A glTF 2.0 file's JSON and its buffers, for the parts boxcast reads itself rather than through
// assimp (animation samplers: rig_import.h says why). Every index, offset and count is checked
// before a byte is read, and a problem is an InputError naming the file and the field that led
// there ("animations[0].samplers[1].input: accessor 7 ...").
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace boxcast {

// The component types an accessor may have where it is read.
enum class Components {
  floats,
  // float, or a normalized integer (glTF 2.0 allows them for rotation and weights), read as the
  // spec's c / 127, c / 255, c / 32767, c / 65535
  floats_or_normalized,
  indices,  // unsigned byte or short, not normalized (JOINTS_n), read as their values
};

// What an accessor may hold where it is read: its type ("SCALAR", "VEC3", "VEC4") and components.
struct AccessorRule {
  const char* type = "SCALAR";
  Components components = Components::floats;
};

class GltfDocument {
 public:
  // Reads a .gltf (JSON) or .glb (binary container: JSON chunk, optional BIN chunk). Buffers are
  // read when an accessor first needs them.
  explicit GltfDocument(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  const nlohmann::json& json() const { return json_; }

  // The accessor that `reference` (a JSON value found at `field`) names, as floats: count *
  // components of the rule's type, sparse substitutions applied, every value finite.
  std::vector<float> readFloats(const nlohmann::json& reference, const std::string& field,
                                AccessorRule rule) const;

  // The element count of that accessor, checked as readFloats checks it.
  size_t accessorCount(const nlohmann::json& reference, const std::string& field,
                       AccessorRule rule) const;

  // An error about this file: "<path>: <field>: <problem>".
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const;

 private:
  std::span<const uint8_t> bufferView(const nlohmann::json& reference,
                                      const std::string& field) const;
  const std::vector<uint8_t>& buffer(size_t index) const;
  const nlohmann::json& accessor(const nlohmann::json& reference, const std::string& field,
                                 AccessorRule rule) const;

  std::filesystem::path path_;
  nlohmann::json json_;
  std::vector<uint8_t> glb_binary_;  // a .glb's BIN chunk
  bool glb_ = false;
  mutable std::map<size_t, std::vector<uint8_t>> buffers_;
};

// A member of a JSON object, or null where it is absent (or `object` is not an object).
const nlohmann::json& gltfMember(const nlohmann::json& object, const char* key);

// An array member of a JSON object (empty when absent); `field` names it for errors.
const nlohmann::json& gltfArray(const GltfDocument& doc, const nlohmann::json& object,
                                const char* key, const std::string& field);

// An index member, checked to be an integer in [0, size).
size_t gltfIndex(const GltfDocument& doc, const nlohmann::json& value, size_t size,
                 const std::string& field, const char* what);

}  // namespace boxcast
