// The MD2 layout as Quake II's own loader (qcommon/qfiles.h) and assimp's MD2 reader read it: all
// fields little-endian, the header seventeen 32-bit integers, a triangle six 16-bit indices (three
// vertices, three texture coordinates), a frame 40 bytes of scale, translation and name followed
// by four bytes per vertex (three coordinates and a normal index).
#include "baker/md2_frames.h"

#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/input_error.h"

namespace boxcast {
namespace fs = std::filesystem;
namespace {

constexpr size_t kHeaderBytes = 17 * 4;
constexpr size_t kTriangleBytes = 12;
constexpr size_t kFrameHeaderBytes = 40;
constexpr size_t kFrameNameBytes = 16;
// Quake II's own limits are 2048 vertices, 4096 triangles and 512 frames; a header far beyond them
// is refused before it allocates what the file cannot fill.
constexpr uint64_t kMaxKeyedPositions = uint64_t(1) << 24;

uint32_t u32(const std::vector<uint8_t>& bytes, size_t at) {
  return uint32_t(bytes[at]) | uint32_t(bytes[at + 1]) << 8 | uint32_t(bytes[at + 2]) << 16 |
         uint32_t(bytes[at + 3]) << 24;
}

uint16_t u16(const std::vector<uint8_t>& bytes, size_t at) {
  return uint16_t(bytes[at] | bytes[at + 1] << 8);
}

float f32(const std::vector<uint8_t>& bytes, size_t at) {
  const uint32_t bits = u32(bytes, at);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

constexpr size_t kSkinBytes = 64;
constexpr size_t kTexCoordBytes = 4;

struct Header {
  uint32_t frame_bytes, skins, vertices, texcoords, triangles, frames;
  uint32_t skins_at, texcoords_at, triangles_at, frames_at;
};

Header checkedHeader(const fs::path& path, const std::vector<uint8_t>& bytes) {
  if (bytes.size() < kHeaderBytes)
    throw InputError(path, "MD2 header truncated (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), "IDP2", 4) != 0)
    throw InputError(path, "not an MD2 file (no IDP2 magic)");
  if (u32(bytes, 4) != 8)
    throw InputError(path, "MD2 version " + std::to_string(u32(bytes, 4)) + " (boxcast reads 8)");
  // The header after its magic and version: skin width and height, then frame size, the counts
  // of skins, vertices, texture coordinates, triangles, GL commands and frames, then the offsets
  // of skins, texture coordinates, triangles, frames, GL commands and the end.
  const Header h{u32(bytes, 16), u32(bytes, 20), u32(bytes, 24), u32(bytes, 28), u32(bytes, 32),
                 u32(bytes, 40), u32(bytes, 44), u32(bytes, 48), u32(bytes, 52), u32(bytes, 56)};
  auto field = [&](const char* name, uint64_t value) {
    return std::string(name) + " " + std::to_string(value);
  };
  if (h.frames == 0) throw InputError(path, "MD2 header: num_frames is 0");
  if (h.vertices == 0) throw InputError(path, "MD2 header: num_vertices is 0");
  if (h.triangles == 0) throw InputError(path, "MD2 header: num_tris is 0");
  if (h.frame_bytes < kFrameHeaderBytes + 4 * uint64_t(h.vertices))
    throw InputError(path, "MD2 header: " + field("framesize", h.frame_bytes) +
                               " is too small for " + field("num_vertices", h.vertices));
  // Every table the header points at lies inside the file (assimp reads the skins' and texture
  // coordinates' too).
  auto inside = [&](const char* offset_name, uint64_t offset, const char* count_name,
                    uint64_t count, uint64_t bytes_each) {
    if (offset + count * bytes_each > bytes.size())
      throw InputError(path, "MD2 header: " + field(offset_name, offset) + " with " +
                                 field(count_name, count) + " of " + std::to_string(bytes_each) +
                                 " bytes runs past the end of the file (" +
                                 std::to_string(bytes.size()) + " bytes)");
  };
  inside("ofs_skins", h.skins_at, "num_skins", h.skins, kSkinBytes);
  inside("ofs_st", h.texcoords_at, "num_st", h.texcoords, kTexCoordBytes);
  inside("ofs_tris", h.triangles_at, "num_tris", h.triangles, kTriangleBytes);
  inside("ofs_frames", h.frames_at, "num_frames", h.frames, h.frame_bytes);
  if (u32(bytes, 64) > bytes.size())
    throw InputError(path, "MD2 header: " + field("ofs_end", u32(bytes, 64)) +
                               " is past the end of the file (" + std::to_string(bytes.size()) +
                               " bytes)");
  if (uint64_t(h.frames) * h.triangles * 3 > kMaxKeyedPositions)
    throw InputError(path, "MD2 header: " + field("num_frames", h.frames) + " of " +
                               field("num_tris", h.triangles) + " is more than boxcast keys");
  return h;
}

}  // namespace

Md2Model readMd2(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  const Header h = checkedHeader(path, bytes);
  std::vector<uint16_t> corners(3 * size_t(h.triangles));
  for (uint32_t t = 0; t < h.triangles; ++t)
    for (int k = 0; k < 3; ++k) {
      const size_t at = h.triangles_at + kTriangleBytes * t;
      const uint16_t v = u16(bytes, at + 2 * k), st = u16(bytes, at + 6 + 2 * k);
      if (v >= h.vertices)
        throw InputError(path, "MD2 triangle " + std::to_string(t) + " names vertex " +
                                   std::to_string(v) + " of " + std::to_string(h.vertices));
      if (h.texcoords > 0 && st >= h.texcoords)
        throw InputError(path, "MD2 triangle " + std::to_string(t) + " names texture coordinate " +
                                   std::to_string(st) + " of " + std::to_string(h.texcoords));
      corners[3 * t + k] = v;
    }
  Md2Model model;
  model.frame_names.reserve(h.frames);
  model.frames.reserve(h.frames);
  for (uint32_t f = 0; f < h.frames; ++f) {
    const size_t at = h.frames_at + size_t(h.frame_bytes) * f;
    const glm::vec3 scale(f32(bytes, at), f32(bytes, at + 4), f32(bytes, at + 8));
    const glm::vec3 shift(f32(bytes, at + 12), f32(bytes, at + 16), f32(bytes, at + 20));
    const char* name = reinterpret_cast<const char*>(bytes.data() + at + 24);
    model.frame_names.emplace_back(name, strnlen(name, kFrameNameBytes));
    std::vector<glm::vec3>& positions = model.frames.emplace_back();
    positions.reserve(corners.size());
    const size_t vertices_at = at + kFrameHeaderBytes;
    for (uint16_t v : corners) {
      const uint8_t* q = bytes.data() + vertices_at + 4 * size_t(v);
      // assimp's arithmetic, coordinate by coordinate: a byte times the scale, plus the
      // translation.
      glm::vec3 p;
      for (int c = 0; c < 3; ++c) {
        p[c] = float(q[c]) * scale[c];
        p[c] += shift[c];
      }
      positions.push_back(p);
    }
  }
  return model;
}

std::vector<Md2Animation> md2Animations(const std::vector<std::string>& frame_names) {
  std::vector<Md2Animation> runs;
  for (uint32_t f = 0; f < frame_names.size(); ++f) {
    std::string name = frame_names[f];
    while (!name.empty() && std::isdigit(static_cast<unsigned char>(name.back()))) name.pop_back();
    if (name.empty()) name = "frames";
    if (runs.empty() || runs.back().name != name) runs.push_back({name, f, 0});
    ++runs.back().frame_count;
  }
  return runs;
}

std::vector<Clip> md2Clips(Md2Model model) {
  std::vector<Clip> clips;
  for (const Md2Animation& run : md2Animations(model.frame_names)) {
    Clip& clip = clips.emplace_back();
    clip.name = run.name;
    clip.duration_s = double(run.frame_count - 1) / kMd2FramesPerSecond;
    for (uint32_t k = 0; k < run.frame_count; ++k) {
      clip.vertex_keys.times.push_back(float(double(k) / kMd2FramesPerSecond));
      clip.vertex_keys.positions.push_back(std::move(model.frames[run.first_frame + k]));
    }
  }
  return clips;
}

}  // namespace boxcast
