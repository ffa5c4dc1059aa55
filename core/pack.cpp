// Pack folder I/O. Layout of the images (binding for the runtime loader):
//
//   planar_depth.exr     RGBA, pixel type HALF: channel c of texel (i, j) = layer c. Scanline y holds
//                        v index j = y, written j = 0 first (no vertical flip). Layers 4..7, when
//                        layer_count > 4, go the same way to planar_depth_1.exr (manifest key
//                        planar.depth_file_1). Channels beyond layer_count hold 1 (an empty layer).
//                        HALF resolves 2^-11 of the box depth near 1: 8x finer than a texel at 256,
//                        about one texel at 2048 (switch to FLOAT if resolutions grow past that).
//   planar_normal_L.png  RGB uint8, round(n * 127.5 + 127.5) per component, same row order.
//                        An empty normal (0,0,0) encodes as (128,128,128); readPack decodes
//                        anything shorter than 0.5 back to (0,0,0) and renormalises the rest.
#include "core/pack.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "core/input_error.h"

namespace boxcast {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kChannelsPerDepthFile = 4;
constexpr const char* kManifestName = "manifest.json";

int depthFileCount(int layer_count) { return (layer_count + kChannelsPerDepthFile - 1) / kChannelsPerDepthFile; }

std::string depthFileName(int file_index) {
  return file_index == 0 ? "planar_depth.exr" : "planar_depth_" + std::to_string(file_index) + ".exr";
}

std::string normalFileName(int layer) { return "planar_normal_" + std::to_string(layer) + ".png"; }

std::string depthFileKey(int file_index) {
  return file_index == 0 ? "depth_file" : "depth_file_" + std::to_string(file_index);
}

// ---- writing -------------------------------------------------------------------------------

// `pixels` is in `buffer_type`; OIIO converts it to the file's `file_type`.
void writeImage(const fs::path& path, int resolution, int channels, OIIO::TypeDesc file_type,
                OIIO::TypeDesc buffer_type, const void* pixels) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw std::runtime_error(path.string() + ": cannot create image writer: " + OIIO::geterror());
  const OIIO::ImageSpec spec(resolution, resolution, channels, file_type);
  if (!out->open(path.string(), spec) || !out->write_image(buffer_type, pixels) || !out->close())
    throw std::runtime_error(path.string() + ": image write failed: " + out->geterror());
}

void writeDepthFiles(const fs::path& dir, const PlanarLayers& planar) {
  const size_t texels = static_cast<size_t>(planar.resolution) * planar.resolution;
  if (planar.depth.size() != texels * planar.layer_count)
    throw std::invalid_argument("writePack: planar.depth has the wrong size");
  std::vector<float> rgba(texels * kChannelsPerDepthFile);
  for (int f = 0; f < depthFileCount(planar.layer_count); ++f) {
    for (size_t t = 0; t < texels; ++t)
      for (int c = 0; c < kChannelsPerDepthFile; ++c) {
        const int layer = f * kChannelsPerDepthFile + c;
        rgba[t * kChannelsPerDepthFile + c] =
            layer < planar.layer_count ? planar.depth[t * planar.layer_count + layer] : 1.0f;
      }
    writeImage(dir / depthFileName(f), planar.resolution, kChannelsPerDepthFile, OIIO::TypeDesc::HALF,
               OIIO::TypeDesc::FLOAT, rgba.data());
  }
}

void writeNormalFiles(const fs::path& dir, const PlanarLayers& planar) {
  const size_t texels = static_cast<size_t>(planar.resolution) * planar.resolution;
  if (planar.normal.size() != texels * planar.layer_count)
    throw std::invalid_argument("writePack: planar.normal has the wrong size");
  std::vector<uint8_t> rgb(texels * 3);
  for (int layer = 0; layer < planar.layer_count; ++layer) {
    for (size_t t = 0; t < texels; ++t) {
      const glm::vec3 n = glm::clamp(planar.normal[t * planar.layer_count + layer], -1.0f, 1.0f);
      for (int c = 0; c < 3; ++c) rgb[t * 3 + c] = static_cast<uint8_t>(std::lround(n[c] * 127.5f + 127.5f));
    }
    writeImage(dir / normalFileName(layer), planar.resolution, 3, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8,
               rgb.data());
  }
}

json manifestJson(const Pack& pack) {
  const PackManifest& m = pack.manifest;
  const PlanarLayers& p = pack.planar;
  json depth_files = json::object();
  json normal_files = json::array();
  for (int l = 0; l < p.layer_count; ++l) normal_files.push_back(normalFileName(l));
  json planar = {{"resolution", p.resolution}, {"layer_count", p.layer_count}, {"axis", p.axis},
                 {"normal_files", normal_files}};
  for (int f = 0; f < depthFileCount(p.layer_count); ++f) planar[depthFileKey(f)] = depthFileName(f);
  return {{"format_version", m.format_version},
          {"source_mesh", m.source_mesh},
          {"source_hash", m.source_hash},
          {"settings_hash", m.settings_hash},
          {"settings", m.settings},
          {"box", {{"min", {m.box.min.x, m.box.min.y, m.box.min.z}}, {"max", {m.box.max.x, m.box.max.y, m.box.max.z}}}},
          {"bake_report",
           {{"lost_surface_fraction", m.lost_surface_fraction}, {"max_depth_complexity", m.max_depth_complexity}}},
          {"planar", planar}};
}

std::string randomSuffix() {
  std::random_device device;
  std::ostringstream s;
  s << std::hex << device() << device();
  return s.str();
}

// ---- reading -------------------------------------------------------------------------------

// Looks up a dotted field ("planar.resolution") and names it in every error.
class ManifestReader {
 public:
  ManifestReader(fs::path file, const json& root) : file_(std::move(file)), root_(root) {}

  const json& field(const std::string& name) const {
    const json* node = &root_;
    size_t start = 0;
    while (true) {
      const size_t dot = name.find('.', start);
      const std::string key = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object() || !node->contains(key)) fail(name, "missing");
      node = &(*node)[key];
      if (dot == std::string::npos) return *node;
      start = dot + 1;
    }
  }

  int integer(const std::string& name, int lo, int hi) const {
    const json& v = field(name);
    if (!v.is_number_integer()) fail(name, "expected an integer");
    const auto value = v.get<long long>();
    if (value < lo || value > hi)
      fail(name, std::to_string(value) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<int>(value);
  }

  double number(const std::string& name) const {
    const json& v = field(name);
    if (!v.is_number()) fail(name, "expected a number");
    const double value = v.get<double>();
    if (!std::isfinite(value)) fail(name, "not finite");
    return value;
  }

  std::string string(const std::string& name) const {
    const json& v = field(name);
    if (!v.is_string()) fail(name, "expected a string");
    return v.get<std::string>();
  }

  glm::vec3 vec3(const std::string& name) const {
    const json& v = field(name);
    if (!v.is_array() || v.size() != 3) fail(name, "expected an array of 3 numbers");
    glm::vec3 out;
    for (int c = 0; c < 3; ++c) {
      if (!v[c].is_number() || !std::isfinite(v[c].get<double>())) fail(name, "expected 3 finite numbers");
      out[c] = v[c].get<float>();
    }
    return out;
  }

  // An image named by the manifest: a plain file name inside the pack folder.
  std::string imageName(const std::string& name, const json& v) const {
    if (!v.is_string()) fail(name, "expected a file name");
    const std::string file = v.get<std::string>();
    if (file.empty() || file.find('/') != std::string::npos || file.find('\\') != std::string::npos ||
        file.find("..") != std::string::npos)
      fail(name, "'" + file + "' is not a file name inside the pack");
    return file;
  }

  [[noreturn]] void fail(const std::string& name, const std::string& problem) const {
    throw InputError(file_, "field '" + name + "': " + problem);
  }

 private:
  fs::path file_;
  const json& root_;
};

// Opens an image, checks its header against what the manifest says, then reads it as float.
std::vector<float> readImage(const fs::path& path, const std::string& field, int resolution, int channels) {
  if (!fs::is_regular_file(path)) throw InputError(path, "missing (named by manifest field '" + field + "')");
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw InputError(path, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width != resolution || spec.height != resolution)
    throw InputError(path, "size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                               " does not match manifest field 'planar.resolution' = " + std::to_string(resolution));
  if (spec.nchannels != channels)
    throw InputError(path, std::to_string(spec.nchannels) + " channels, expected " + std::to_string(channels));
  std::vector<float> pixels(static_cast<size_t>(resolution) * resolution * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw InputError(path, "cannot read pixels: " + in->geterror());
  return pixels;
}

}  // namespace

void writePack(const fs::path& dir, const Pack& pack) {
  const PlanarLayers& planar = pack.planar;
  if (planar.resolution < 1 || planar.layer_count < 2 || planar.layer_count % 2 != 0)
    throw std::invalid_argument("writePack: planar resolution or layer count out of range");

  const fs::path target = fs::absolute(dir);
  const std::string unique = std::to_string(::getpid()) + "-" + randomSuffix();
  const fs::path tmp = target.parent_path() / (target.filename().string() + ".tmp-" + unique);
  const fs::path backup = target.parent_path() / (target.filename().string() + ".old-" + unique);
  try {
    fs::create_directories(tmp);
    writeDepthFiles(tmp, planar);
    writeNormalFiles(tmp, planar);
    // The manifest goes last: a folder without one is never mistaken for a pack.
    {
      std::ofstream out(tmp / kManifestName);
      out << manifestJson(pack).dump(2) << "\n";
      if (!out.flush()) throw std::runtime_error((tmp / kManifestName).string() + ": write failed");
    }
    const bool replacing = fs::exists(target);
    if (replacing) fs::rename(target, backup);
    try {
      fs::rename(tmp, target);
    } catch (...) {
      if (replacing) fs::rename(backup, target);  // put the old pack back before reporting
      throw;
    }
    if (replacing) fs::remove_all(backup);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
}

Pack readPack(const fs::path& dir) {
  const fs::path manifest_path = dir / kManifestName;
  if (!fs::is_regular_file(manifest_path)) throw InputError(manifest_path, "missing (not a pack folder?)");
  json root;
  try {
    std::ifstream in(manifest_path);
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(manifest_path, std::string("malformed JSON: ") + e.what());
  }
  const ManifestReader reader(manifest_path, root);

  Pack pack;
  PackManifest& m = pack.manifest;
  m.format_version = reader.integer("format_version", 0, 1 << 30);
  if (m.format_version != kPackFormatVersion)
    reader.fail("format_version", std::to_string(m.format_version) + ", this build reads version " +
                                      std::to_string(kPackFormatVersion) + " (re-bake the pack)");
  m.source_mesh = reader.string("source_mesh");
  m.source_hash = reader.string("source_hash");
  m.settings_hash = reader.string("settings_hash");
  m.settings = reader.string("settings");
  m.box.min = reader.vec3("box.min");
  m.box.max = reader.vec3("box.max");
  if (!glm::all(glm::lessThan(m.box.min, m.box.max))) reader.fail("box", "min must be below max on every axis");
  m.lost_surface_fraction = reader.number("bake_report.lost_surface_fraction");
  if (m.lost_surface_fraction < 0.0 || m.lost_surface_fraction > 1.0)
    reader.fail("bake_report.lost_surface_fraction", "outside 0..1");
  m.max_depth_complexity = reader.integer("bake_report.max_depth_complexity", 0, 1 << 30);

  PlanarLayers& p = pack.planar;
  p.resolution = reader.integer("planar.resolution", 1, 8192);
  p.layer_count = reader.integer("planar.layer_count", 2, 8);
  if (p.layer_count % 2 != 0) reader.fail("planar.layer_count", "must be even (entry/exit pairs)");
  p.axis = reader.integer("planar.axis", 0, 2);

  // Check every name and header before reading any pixels, so a bad pack fails fast.
  std::vector<std::string> depth_names;
  for (int f = 0; f < depthFileCount(p.layer_count); ++f) {
    const std::string key = "planar." + depthFileKey(f);
    depth_names.push_back(reader.imageName(key, reader.field(key)));
  }
  const json& normal_list = reader.field("planar.normal_files");
  if (!normal_list.is_array() || static_cast<int>(normal_list.size()) != p.layer_count)
    reader.fail("planar.normal_files", "expected an array of planar.layer_count file names");
  std::vector<std::string> normal_names;
  for (size_t l = 0; l < normal_list.size(); ++l)
    normal_names.push_back(reader.imageName("planar.normal_files[" + std::to_string(l) + "]", normal_list[l]));

  const size_t texels = static_cast<size_t>(p.resolution) * p.resolution;
  p.depth.assign(texels * p.layer_count, 1.0f);
  for (int f = 0; f < depthFileCount(p.layer_count); ++f) {
    const fs::path path = dir / depth_names[f];
    const std::vector<float> rgba = readImage(path, "planar." + depthFileKey(f), p.resolution, kChannelsPerDepthFile);
    for (size_t t = 0; t < texels; ++t)
      for (int c = 0; c < kChannelsPerDepthFile; ++c) {
        const int layer = f * kChannelsPerDepthFile + c;
        if (layer >= p.layer_count) continue;
        const float d = rgba[t * kChannelsPerDepthFile + c];
        if (!std::isfinite(d)) throw InputError(path, "non-finite depth at texel " + std::to_string(t));
        p.depth[t * p.layer_count + layer] = d;
      }
  }
  p.normal.assign(texels * p.layer_count, glm::vec3(0.0f));
  for (int l = 0; l < p.layer_count; ++l) {
    const std::vector<float> rgb =
        readImage(dir / normal_names[l], "planar.normal_files[" + std::to_string(l) + "]", p.resolution, 3);
    for (size_t t = 0; t < texels; ++t) {
      const glm::vec3 n = glm::vec3(rgb[3 * t], rgb[3 * t + 1], rgb[3 * t + 2]) * 2.0f - 1.0f;
      const float len = glm::length(n);
      p.normal[t * p.layer_count + l] = len < 0.5f ? glm::vec3(0.0f) : n / len;
    }
  }
  return pack;
}

std::string fnv1a64Hex(const void* data, size_t size) {
  uint64_t hash = 14695981039346656037ull;
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace boxcast
