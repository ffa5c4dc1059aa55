// Layer grids <-> image files (layout in pack_images.h), through core/image_codec.h.
#include "core/pack_images.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/image_codec.h"
#include "core/input_error.h"
#include "core/png_check.h"
#include "core/triangle_mesh.h"

namespace boxcast {
namespace fs = std::filesystem;

namespace {

constexpr int kChannelsPerDepthFile = 4;

void writeImage(const fs::path& path, int width, int height, int channels, SampleType file_type,
                SampleType buffer_type, const void* pixels) {
  try {
    imageCodec().write(path, path, ImageFormat{width, height, channels, file_type, {}}, buffer_type, pixels);
  } catch (const ImageCodecError& e) {
    throw std::runtime_error(path.string() + (e.unknownFormat() ? ": cannot create image writer: " : ": image write failed: ") +
                             e.what());
  }
}

// OpenEXR allocates (and clears) as many bytes as a header attribute claims before reading it, so a
// 400-byte depth file claiming an 800 MB string took 15 s and 1 GB to refuse (fuzz finding
// pack_images/slow_exr_attribute_size_beyond_file). The header's attributes (name, type, int32
// size, value; an empty name ends a header, and a multi-part file's list of headers) are walked
// first and a size beyond the file's end is refused. Files without the EXR magic pass.
void checkExrAttributeSizes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 || bytes.compare(0, 4, "\x76\x2f\x31\x01") != 0) return;
  const bool multipart = (static_cast<unsigned char>(bytes[5]) & 0x10) != 0;  // version flag 0x1000
  size_t at = 8;
  const auto word = [&] {  // a NUL-terminated name
    const size_t end = bytes.find('\0', at);
    if (end == std::string::npos)
      throw InputError(path, "EXR header runs past the end of the file");
    std::string name = bytes.substr(at, end - at);
    at = end + 1;
    return name;
  };
  for (bool first = true;; first = false) {
    std::string name = word();
    if (name.empty() && (!multipart || !first)) return;  // end of the (last) header
    for (; !name.empty(); name = word()) {
      word();  // the attribute's type
      int32_t size = -1;
      if (at + 4 <= bytes.size()) std::memcpy(&size, bytes.data() + at, 4);
      at += 4;
      if (size < 0 || at > bytes.size() || static_cast<size_t>(size) > bytes.size() - at)
        throw InputError(path, "EXR header attribute '" + name.substr(0, 40) + "' claims " +
                                   std::to_string(size) + " bytes, more than the file holds");
      at += static_cast<size_t>(size);
    }
    if (!multipart) return;
  }
}

// Opens an image and checks its header (existence, size, channels) against the manifest.
std::unique_ptr<ImageReader> openChecked(const fs::path& path, const std::string& name_field,
                                         const std::string& field, int width, int height, int channels) {
  if (!fs::is_regular_file(path)) throw InputError(path, "missing (named by manifest field " + name_field + ")");
  checkExrAttributeSizes(path);
  std::unique_ptr<ImageReader> in = openImage(path, "cannot read image");
  const ImageFormat& spec = in->format();
  if (spec.width != width || spec.height != height)
    throw InputError(path, "size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                               " does not match manifest field '" + field + "' (expected " + std::to_string(width) +
                               "x" + std::to_string(height) + ")");
  if (spec.channels != channels)
    throw InputError(path, std::to_string(spec.channels) + " channels, expected " + std::to_string(channels) +
                               " (manifest field " + name_field + ")");
  return in;
}

// Opens an image, checks its header against the expected size before reading any pixels.
std::vector<float> readImage(const fs::path& path, const std::string& name_field, const std::string& field, int width,
                             int height, int channels) {
  auto in = openChecked(path, name_field, field, width, height, channels);
  std::vector<float> pixels(static_cast<size_t>(width) * height * channels);
  readImagePixels(*in, path, channels, pixels.data(), "cannot read pixels");
  return pixels;
}

const PlanarLayers& level(const PlanarLayers& grid, int mip) { return mip == 0 ? grid : grid.mips.at(mip - 1); }

}  // namespace

LayerImageNames layerImageNames(const std::string& prefix, int layer_count, bool caps) {
  LayerImageNames names;
  names.key = prefix;
  for (int f = 0; f * kChannelsPerDepthFile < layer_count; ++f)
    names.depth.push_back(prefix + (f == 0 ? "_depth.exr" : "_depth_" + std::to_string(f) + ".exr"));
  if (caps)
    for (int l = 0; l < layer_count; ++l) names.cap.push_back(prefix + "_cap_" + std::to_string(l) + ".png");
  for (int l = 0; l < layer_count; ++l) {
    names.normal.push_back(prefix + "_normal_" + std::to_string(l) + ".png");
    names.albedo.push_back(prefix + "_albedo_" + std::to_string(l) + ".png");
  }
  return names;
}

std::string mipFileName(const std::string& level0, int mip) {
  if (mip == 0) return level0;
  const size_t dot = level0.rfind('.');
  return level0.substr(0, dot) + ".mip" + std::to_string(mip) + level0.substr(dot);
}

void writeLayerImages(const fs::path& dir, const LayerImageNames& names, const std::vector<const PlanarLayers*>& stack) {
  const PlanarLayers& first = *stack.at(0);
  const int layers = first.layer_count;
  for (const PlanarLayers* grid : stack)
    if (grid->resolution != first.resolution || grid->layer_count != layers || grid->mips.size() != first.mips.size())
      throw std::invalid_argument("writePack: stacked grids differ in size or mips");
  for (int mip = 0; mip <= static_cast<int>(first.mips.size()); ++mip) {
    const int r = level(first, mip).resolution;
    const size_t texels = static_cast<size_t>(r) * r;
    const size_t total = texels * stack.size();
    for (const PlanarLayers* grid : stack) {
      const PlanarLayers& g = level(*grid, mip);
      if (g.depth.size() != texels * layers || g.normal.size() != texels * layers ||
          (!g.albedo.empty() && g.albedo.size() != texels * layers))
        throw std::invalid_argument("writePack: layer arrays have the wrong size");
    }
    std::vector<float> rgba(total * kChannelsPerDepthFile);
    for (size_t f = 0; f < names.depth.size(); ++f) {
      for (size_t s = 0; s < stack.size(); ++s) {
        const PlanarLayers& g = level(*stack[s], mip);
        for (size_t t = 0; t < texels; ++t)
          for (int c = 0; c < kChannelsPerDepthFile; ++c) {
            const int layer = static_cast<int>(f) * kChannelsPerDepthFile + c;
            rgba[(s * texels + t) * kChannelsPerDepthFile + c] = layer < layers ? g.depth[t * layers + layer] : 1.0f;
          }
      }
      writeImage(dir / mipFileName(names.depth[f], mip), r, r * static_cast<int>(stack.size()), kChannelsPerDepthFile,
                 SampleType::Half, SampleType::Float, rgba.data());
    }
    if (mip == 0 && !names.cap.empty()) {
      std::vector<uint8_t> flags(total);
      for (int l = 0; l < layers; ++l) {
        for (size_t s = 0; s < stack.size(); ++s) {
          const PlanarLayers& g = *stack[s];
          if (g.cap.size() != texels * layers) throw std::invalid_argument("writePack: cap flags missing or of the wrong size");
          for (size_t t = 0; t < texels; ++t) flags[s * texels + t] = g.cap[t * layers + l];
        }
        writeImage(dir / names.cap[l], r, r * static_cast<int>(stack.size()), 1, SampleType::UInt8, SampleType::UInt8,
                   flags.data());
      }
    }
    std::vector<uint8_t> rgb(total * 3);
    for (int l = 0; l < layers; ++l) {
      for (int kind = 0; kind < 2; ++kind) {  // 0 = normal, 1 = albedo
        for (size_t s = 0; s < stack.size(); ++s) {
          const PlanarLayers& g = level(*stack[s], mip);
          for (size_t t = 0; t < texels; ++t) {
            uint8_t* out = &rgb[(s * texels + t) * 3];
            if (kind == 0) {
              const glm::vec3 n = glm::clamp(g.normal[t * layers + l], -1.0f, 1.0f);
              for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>(std::lround(n[c] * 127.5f + 127.5f));
            } else {
              const glm::vec3 a = g.albedo.empty() ? glm::vec3(kDefaultAlbedo) : glm::clamp(g.albedo[t * layers + l], 0.0f, 1.0f);
              for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>(std::lround(a[c] * 255.0f));
            }
          }
        }
        const std::string& name = kind == 0 ? names.normal[l] : names.albedo[l];
        writeImage(dir / mipFileName(name, mip), r, r * static_cast<int>(stack.size()), 3, SampleType::UInt8,
                   SampleType::UInt8, rgb.data());
      }
    }
  }
}

void readLayerImages(const fs::path& dir, const LayerImageNames& names, int mip, const std::string& field,
                     const std::vector<PlanarLayers*>& stack) {
  const int r = stack.at(0)->resolution, layers = stack[0]->layer_count;
  const int height = r * static_cast<int>(stack.size());
  const size_t texels = static_cast<size_t>(r) * r;
  // The manifest field behind a file name, as errors quote it: a mip file is the named file at a
  // level that <key>.mip_levels asks for.
  const auto named = [&](const std::string& name_field) {
    return "'" + name_field + "'" +
           (mip == 0 ? "" : " at mip level " + std::to_string(mip) + " of '" + names.key + ".mip_levels'");
  };
  // Every header of this level first: a hostile manifest (huge resolution, tiny images) is refused
  // before the layer arrays are allocated.
  for (size_t f = 0; f < names.depth.size(); ++f)
    openChecked(packImagePath(dir, mipFileName(names.depth[f], mip)),
                named(names.key + (f == 0 ? ".depth_file" : ".depth_file_" + std::to_string(f))), field, r, height,
                kChannelsPerDepthFile);
  for (int l = 0; l < layers; ++l)
    for (int kind = 0; kind < 2; ++kind) {
      const fs::path png = packImagePath(dir, mipFileName(kind == 0 ? names.normal[l] : names.albedo[l], mip));
      if (fs::is_regular_file(png)) checkPngStructure(png);  // before libpng can print to stderr
      openChecked(png,
                  named(names.key + (kind == 0 ? ".normal_files[" : ".albedo_files[") + std::to_string(l) + "]"),
                  field, r, height, 3);
    }
  const bool caps = mip == 0 && !names.cap.empty();
  const auto cap_field = [&](int l) { return named(names.key + ".cap_files[" + std::to_string(l) + "]"); };
  if (caps)
    for (int l = 0; l < layers; ++l) {
      const fs::path png = packImagePath(dir, names.cap[l]);
      if (fs::is_regular_file(png)) checkPngStructure(png);
      openChecked(png, cap_field(l), field, r, height, 1);
    }
  for (PlanarLayers* g : stack) {
    g->depth.assign(texels * layers, 1.0f);
    g->normal.assign(texels * layers, glm::vec3(0.0f));
    g->albedo.assign(texels * layers, glm::vec3(kDefaultAlbedo));
    if (caps) g->cap.assign(texels * layers, 0);
  }
  if (caps)
    for (int l = 0; l < layers; ++l) {
      const std::vector<float> flags = readImage(packImagePath(dir, names.cap[l]), cap_field(l), field, r, height, 1);
      for (size_t s = 0; s < stack.size(); ++s)
        for (size_t t = 0; t < texels; ++t)
          stack[s]->cap[t * layers + l] = static_cast<uint8_t>(std::lround(std::clamp(flags[s * texels + t], 0.0f, 1.0f) * 255.0f));
    }
  for (size_t f = 0; f < names.depth.size(); ++f) {
    const fs::path path = packImagePath(dir, mipFileName(names.depth[f], mip));
    const std::string name_field = named(names.key + (f == 0 ? ".depth_file" : ".depth_file_" + std::to_string(f)));
    const std::vector<float> rgba = readImage(path, name_field, field, r, height, kChannelsPerDepthFile);
    for (size_t s = 0; s < stack.size(); ++s)
      for (size_t t = 0; t < texels; ++t)
        for (int c = 0; c < kChannelsPerDepthFile; ++c) {
          const int layer = static_cast<int>(f) * kChannelsPerDepthFile + c;
          if (layer >= layers) continue;
          const float d = rgba[(s * texels + t) * kChannelsPerDepthFile + c];
          if (!std::isfinite(d)) throw InputError(path, "non-finite depth at texel " + std::to_string(s * texels + t));
          stack[s]->depth[t * layers + layer] = d;
        }
  }
  for (int l = 0; l < layers; ++l)
    for (int kind = 0; kind < 2; ++kind) {
      const fs::path path = packImagePath(dir, mipFileName(kind == 0 ? names.normal[l] : names.albedo[l], mip));
      const std::string name_field =
          named(names.key + (kind == 0 ? ".normal_files[" : ".albedo_files[") + std::to_string(l) + "]");
      const std::vector<float> rgb = readImage(path, name_field, field, r, height, 3);
      for (size_t s = 0; s < stack.size(); ++s)
        for (size_t t = 0; t < texels; ++t) {
          const float* in = &rgb[(s * texels + t) * 3];
          if (kind == 0) {
            const glm::vec3 n = glm::vec3(in[0], in[1], in[2]) * 2.0f - 1.0f;
            const float len = glm::length(n);
            stack[s]->normal[t * layers + l] = len < 0.5f ? glm::vec3(0.0f) : n / len;
          } else {
            stack[s]->albedo[t * layers + l] = glm::vec3(in[0], in[1], in[2]);
          }
        }
    }
}

fs::path packImagePath(const fs::path& dir, const std::string& name) {
  const fs::path path = dir / name;
  std::error_code error;
  if (fs::is_symlink(path, error)) {
    const fs::path target = fs::weakly_canonical(path, error);
    const fs::path root = fs::weakly_canonical(dir, error);
    const auto [root_end, unused] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
    if (error || root_end != root.end())
      throw InputError(path, "symlink pointing outside the pack folder (" + target.string() + ")");
  }
  return path;
}

}  // namespace boxcast
