// The glTF 2.0 specification's buffers, buffer views and accessors (sections 3.6, 3.7 and 4 of the
// Khronos specification), read defensively: a file assimp accepted can still point an accessor past
// its buffer, since assimp reads only what it imports.
#include "baker/gltf_document.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/input_error.h"

namespace boxcast {
namespace fs = std::filesystem;
using Json = nlohmann::json;
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbBinChunk = 0x004E4942;   // "BIN\0"

enum ComponentType : int {
  kByte = 5120,
  kUnsignedByte = 5121,
  kShort = 5122,
  kUnsignedShort = 5123,
  kUnsignedInt = 5125,
  kFloat = 5126,
};

size_t componentBytes(int type) {
  switch (type) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case kUnsignedInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

size_t componentsOf(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

std::vector<uint8_t> readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

uint32_t le32(const std::vector<uint8_t>& bytes, size_t at) {
  return uint32_t(bytes[at]) | uint32_t(bytes[at + 1]) << 8 | uint32_t(bytes[at + 2]) << 16 |
         uint32_t(bytes[at + 3]) << 24;
}

// RFC 4648 base64 (padding optional); false on a character outside the alphabet.
bool decodeBase64(const std::string& text, std::vector<uint8_t>& out) {
  uint32_t bits = 0;
  int count = 0;
  for (char ch : text) {
    int value;
    if (ch >= 'A' && ch <= 'Z')
      value = ch - 'A';
    else if (ch >= 'a' && ch <= 'z')
      value = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9')
      value = ch - '0' + 52;
    else if (ch == '+')
      value = 62;
    else if (ch == '/')
      value = 63;
    else if (ch == '=')
      break;
    else
      return false;
    bits = bits << 6 | uint32_t(value);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(uint8_t(bits >> count));
    }
  }
  return true;
}

// A relative URI's percent escapes ("my%20mesh.bin").
std::string percentDecoded(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit((unsigned char)uri[i + 1]) &&
        std::isxdigit((unsigned char)uri[i + 2])) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string member(const std::string& field, const char* key) {
  return field + "." + key;
}

uint64_t unsignedMember(const GltfDocument& doc, const Json& object, const char* key,
                        const std::string& field, uint64_t fallback, bool required = false) {
  const auto found = object.find(key);
  if (found == object.end()) {
    if (required) doc.fail(member(field, key), "missing");
    return fallback;
  }
  if (!found->is_number_integer() || found->get<int64_t>() < 0)
    doc.fail(member(field, key), "not a non-negative integer");
  return found->get<uint64_t>();
}

// A component as a float: normalized integers by the spec's rule, or (`raw`) an index's value.
float componentValue(int type, const uint8_t* p, bool raw) {
  if (raw) {
    if (type == kUnsignedByte) return float(p[0]);
    uint16_t s;
    std::memcpy(&s, p, 2);
    return float(s);
  }
  switch (type) {
    case kFloat: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case kByte:
      return std::max(float(int8_t(p[0])) / 127.0f, -1.0f);
    case kUnsignedByte:
      return float(p[0]) / 255.0f;
    case kShort: {
      int16_t s;
      std::memcpy(&s, p, 2);
      return std::max(float(s) / 32767.0f, -1.0f);
    }
    case kUnsignedShort: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return float(s) / 65535.0f;
    }
    default:
      return 0.0f;
  }
}

}  // namespace

void GltfDocument::fail(const std::string& field, const std::string& problem) const {
  throw InputError(path_, field + ": " + problem);
}

GltfDocument::GltfDocument(const fs::path& path) : path_(path) {
  const std::vector<uint8_t> bytes = readFile(path);
  if (bytes.empty()) throw InputError(path, "cannot read (or empty)");
  std::string text;
  if (bytes.size() >= 4 && le32(bytes, 0) == kGlbMagic) {
    glb_ = true;
    if (bytes.size() < 20) throw InputError(path, "GLB header truncated");
    const uint64_t length = le32(bytes, 8);
    if (length > bytes.size())
      throw InputError(path, "GLB length " + std::to_string(length) + " past the end of the file");
    size_t at = 12;
    for (int chunk = 0; at + 8 <= length; ++chunk) {
      const uint64_t chunk_length = le32(bytes, at), type = le32(bytes, at + 4);
      if (at + 8 + chunk_length > length)
        throw InputError(path,
                         "GLB chunk " + std::to_string(chunk) + " runs past the end of the file");
      const auto begin = bytes.begin() + std::ptrdiff_t(at + 8),
                 end = begin + std::ptrdiff_t(chunk_length);
      if (chunk == 0) {
        if (type != kGlbJsonChunk) throw InputError(path, "GLB's first chunk is not JSON");
        text.assign(begin, end);
      } else if (chunk == 1 && type == kGlbBinChunk) {
        glb_binary_.assign(begin, end);
      }
      at += 8 + chunk_length;
    }
    if (text.empty()) throw InputError(path, "GLB without a JSON chunk");
  } else {
    text.assign(bytes.begin(), bytes.end());
  }
  json_ = Json::parse(text, nullptr, false);
  if (json_.is_discarded() || !json_.is_object()) throw InputError(path, "not a glTF JSON object");
}

const Json& gltfMember(const Json& object, const char* key) {
  static const Json null;
  if (!object.is_object()) return null;
  const auto found = object.find(key);
  return found == object.end() ? null : *found;
}

const Json& gltfArray(const GltfDocument& doc, const Json& object, const char* key,
                      const std::string& field) {
  static const Json empty = Json::array();
  const auto found = object.find(key);
  if (found == object.end()) return empty;
  if (!found->is_array()) doc.fail(field, "not an array");
  return *found;
}

size_t gltfIndex(const GltfDocument& doc, const Json& value, size_t size, const std::string& field,
                 const char* what) {
  if (!value.is_number_integer() || value.get<int64_t>() < 0)
    doc.fail(field, std::string("not a ") + what + " index");
  const uint64_t index = value.get<uint64_t>();
  if (index >= size)
    doc.fail(field,
             std::string(what) + " " + std::to_string(index) + " of " + std::to_string(size));
  return size_t(index);
}

const std::vector<uint8_t>& GltfDocument::buffer(size_t index) const {
  if (const auto found = buffers_.find(index); found != buffers_.end()) return found->second;
  const std::string name = "buffers[" + std::to_string(index) + "]";
  const Json& buffer = gltfArray(*this, json_, "buffers", "buffers")[index];
  if (!buffer.is_object()) fail(name, "not an object");
  const uint64_t length = unsignedMember(*this, buffer, "byteLength", name, 0, true);
  std::vector<uint8_t> data;
  const auto uri = buffer.find("uri");
  if (uri == buffer.end()) {
    if (!glb_ || index != 0)
      fail(name, "no uri (only a .glb's first buffer may use the BIN chunk)");
    data = glb_binary_;
  } else {
    if (!uri->is_string()) fail(member(name, "uri"), "not a string");
    const std::string text = uri->get<std::string>();
    if (text.rfind("data:", 0) == 0) {
      const size_t comma = text.find(',');
      if (comma == std::string::npos || text.substr(0, comma).find(";base64") == std::string::npos)
        fail(member(name, "uri"), "a data URI that is not base64");
      if (!decodeBase64(text.substr(comma + 1), data))
        fail(member(name, "uri"), "base64 with a character outside its alphabet");
    } else {
      const fs::path file = path_.parent_path() / percentDecoded(text);
      data = readFile(file);
      if (data.empty() && length > 0) fail(member(name, "uri"), "cannot read " + file.string());
    }
  }
  if (data.size() < length)
    fail(name,
         "byteLength " + std::to_string(length) + " but " + std::to_string(data.size()) + " bytes");
  data.resize(length);
  return buffers_[index] = std::move(data);
}

std::span<const uint8_t> GltfDocument::bufferView(const Json& reference,
                                                  const std::string& field) const {
  const Json& views = gltfArray(*this, json_, "bufferViews", "bufferViews");
  const size_t index = gltfIndex(*this, reference, views.size(), field, "bufferView");
  // The path that led here, then the view's own name: the error says both where and what.
  const std::string name = field + " = bufferViews[" + std::to_string(index) + "]";
  const Json& view = views[index];
  if (!view.is_object()) fail(name, "not an object");
  const Json& buffers = gltfArray(*this, json_, "buffers", "buffers");
  const auto buffer_ref = view.find("buffer");
  if (buffer_ref == view.end()) fail(member(name, "buffer"), "missing");
  const size_t buffer_index =
      gltfIndex(*this, *buffer_ref, buffers.size(), member(name, "buffer"), "buffer");
  const std::vector<uint8_t>& data = buffer(buffer_index);
  const uint64_t offset = unsignedMember(*this, view, "byteOffset", name, 0);
  const uint64_t length = unsignedMember(*this, view, "byteLength", name, 0, true);
  if (offset + length > data.size())
    fail(name, "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                   " run past buffer " + std::to_string(buffer_index) + " (" +
                   std::to_string(data.size()) + " bytes)");
  return std::span<const uint8_t>(data.data() + offset, size_t(length));
}

const Json& GltfDocument::accessor(const Json& reference, const std::string& field,
                                   AccessorRule rule) const {
  const Json& accessors = gltfArray(*this, json_, "accessors", "accessors");
  const size_t index = gltfIndex(*this, reference, accessors.size(), field, "accessor");
  const Json& a = accessors[index];
  const std::string here = field + " (accessor " + std::to_string(index) + ")";
  if (!a.is_object()) fail(here, "not an object");
  const Json& type = gltfMember(a, "type");
  if (!type.is_string() || type.get<std::string>() != rule.type)
    fail(here, "type " + type.dump() + ", expected " + rule.type);
  const Json& component_value = gltfMember(a, "componentType");
  const Json& normalized_value = gltfMember(a, "normalized");
  if (!component_value.is_number_integer()) fail(here, "componentType missing or not an integer");
  if (!normalized_value.is_null() && !normalized_value.is_boolean())
    fail(here, "normalized not true or false");
  const int64_t component = component_value.get<int64_t>();
  const bool normalized = normalized_value.is_boolean() && normalized_value.get<bool>();
  const bool integer = component == kByte || component == kUnsignedByte || component == kShort ||
                       component == kUnsignedShort;
  bool allowed = false;
  const char* expected = "";
  switch (rule.components) {
    case Components::floats:
      allowed = component == kFloat;
      expected = "float";
      break;
    case Components::floats_or_normalized:
      allowed = component == kFloat || (integer && normalized);
      expected = "float or a normalized integer";
      break;
    case Components::indices:
      allowed = (component == kUnsignedByte || component == kUnsignedShort) && !normalized;
      expected = "unsigned byte or short";
      break;
  }
  if (!allowed)
    fail(here, "componentType " + std::to_string(component) + (normalized ? " normalized" : "") +
                   " where " + expected + " is allowed");
  if (unsignedMember(*this, a, "count", here, 0, true) == 0) fail(here, "count 0");
  return a;
}

size_t GltfDocument::accessorCount(const Json& reference, const std::string& field,
                                   AccessorRule rule) const {
  return size_t(accessor(reference, field, rule).at("count").get<uint64_t>());
}

std::vector<float> GltfDocument::readFloats(const Json& reference, const std::string& field,
                                            AccessorRule rule) const {
  const Json& a = accessor(reference, field, rule);
  const std::string here = field + " (accessor " + std::to_string(reference.get<uint64_t>()) + ")";
  const int component = a.at("componentType").get<int>();
  const bool raw = rule.components == Components::indices;
  const size_t width = componentsOf(rule.type), bytes = componentBytes(component);
  const size_t element = width * bytes;
  const uint64_t count = a.at("count").get<uint64_t>();
  // An animation's keys are small; a count far past what any buffer holds is refused before it
  // allocates.
  if (count > (uint64_t(1) << 28))
    fail(here, "count " + std::to_string(count) + " is more than boxcast reads");
  std::vector<float> out(size_t(count) * width, 0.0f);  // no bufferView: zeros, as the spec says
  auto readInto = [&](std::span<const uint8_t> view, uint64_t offset, size_t stride, size_t n,
                      auto&& put, const std::string& what) {
    if (n == 0) return;
    const uint64_t end = offset + uint64_t(stride) * (n - 1) + element;
    if (end > view.size())
      fail(what, "bytes up to " + std::to_string(end) + " run past its bufferView (" +
                     std::to_string(view.size()) + " bytes)");
    for (size_t k = 0; k < n; ++k)
      for (size_t c = 0; c < width; ++c)
        put(k, c, componentValue(component, view.data() + offset + k * stride + c * bytes, raw));
  };
  if (const auto view_ref = a.find("bufferView"); view_ref != a.end()) {
    const std::span<const uint8_t> view = bufferView(*view_ref, member(here, "bufferView"));
    const Json& views = json_["bufferViews"];
    const uint64_t stride_field =
        unsignedMember(*this, views[view_ref->get<size_t>()], "byteStride", here, 0);
    if (stride_field != 0 && stride_field < element)
      fail(here, "byteStride " + std::to_string(stride_field) + " is less than an element (" +
                     std::to_string(element) + " bytes)");
    const size_t stride = stride_field ? size_t(stride_field) : element;
    readInto(
        view, unsignedMember(*this, a, "byteOffset", here, 0), stride, size_t(count),
        [&](size_t k, size_t c, float v) { out[k * width + c] = v; }, here);
  }
  if (const auto sparse = a.find("sparse"); sparse != a.end()) {
    const std::string s = member(here, "sparse");
    if (!sparse->is_object()) fail(s, "not an object");
    const uint64_t n = unsignedMember(*this, *sparse, "count", s, 0, true);
    if (n > count)
      fail(s, "count " + std::to_string(n) + " past the accessor's " + std::to_string(count));
    const Json& indices = gltfMember(*sparse, "indices");
    const Json& values = gltfMember(*sparse, "values");
    const std::string si = member(s, "indices"), sv = member(s, "values");
    if (!indices.is_object() || !indices.contains("bufferView")) fail(si, "no bufferView");
    if (!values.is_object() || !values.contains("bufferView")) fail(sv, "no bufferView");
    const Json& index_type_value = gltfMember(indices, "componentType");
    const int64_t index_type =
        index_type_value.is_number_integer() ? index_type_value.get<int64_t>() : 0;
    const size_t index_bytes = componentBytes(int(index_type));
    if (index_type != kUnsignedByte && index_type != kUnsignedShort && index_type != kUnsignedInt)
      fail(si, "componentType " + std::to_string(index_type) + " is not an unsigned integer type");
    const std::span<const uint8_t> index_view =
        bufferView(gltfMember(indices, "bufferView"), member(si, "bufferView"));
    const uint64_t index_offset = unsignedMember(*this, indices, "byteOffset", si, 0);
    if (index_offset + index_bytes * n > index_view.size()) fail(si, "runs past its bufferView");
    std::vector<size_t> targets(static_cast<size_t>(n));
    for (size_t k = 0; k < n; ++k) {
      const uint8_t* p = index_view.data() + index_offset + k * index_bytes;
      uint32_t t = 0;
      for (size_t b = 0; b < index_bytes; ++b) t |= uint32_t(p[b]) << (8 * b);
      if (t >= count) fail(si, "index " + std::to_string(t) + " of " + std::to_string(count));
      if (k > 0 && t <= targets[k - 1]) fail(si, "indices not increasing");
      targets[k] = t;
    }
    const std::span<const uint8_t> value_view =
        bufferView(gltfMember(values, "bufferView"), member(sv, "bufferView"));
    readInto(
        value_view, unsignedMember(*this, values, "byteOffset", sv, 0), element, size_t(n),
        [&](size_t k, size_t c, float v) { out[targets[k] * width + c] = v; }, sv);
  }
  for (float v : out)
    if (!std::isfinite(v)) fail(here, "NaN or infinite values");
  return out;
}

}  // namespace boxcast
