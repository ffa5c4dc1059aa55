// PNG chunk walk (png_check.h): signature, then length / type / data / CRC-32 chunks up to IEND.
#include "core/png_check.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include "core/input_error.h"

namespace boxcast {
namespace fs = std::filesystem;

namespace {

// CRC-32 (ISO 3309, as PNG uses it), table-driven: packs hold megabytes of PNG.
uint32_t crc32(const unsigned char* data, size_t size) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
      t[n] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace

void checkPngStructure(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (bytes.size() < 8 || bytes.compare(0, 8, kSignature, 8) != 0) return;  // not a PNG: OIIO decides
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  auto be32 = [&](size_t at) {
    return (uint32_t{data[at]} << 24) | (uint32_t{data[at + 1]} << 16) | (uint32_t{data[at + 2]} << 8) | data[at + 3];
  };
  for (size_t at = 8;;) {
    if (at + 12 > bytes.size()) throw InputError(path, "corrupt PNG texture: truncated (no IEND chunk)");
    const uint64_t length = be32(at);
    const std::string type = bytes.substr(at + 4, 4);
    if (at + 12 + length > bytes.size())
      throw InputError(path, "corrupt PNG texture: chunk " + type + " runs past the end of the file");
    if (crc32(data + at + 4, 4 + length) != be32(at + 8 + length))
      throw InputError(path, "corrupt PNG texture: chunk " + type + " fails its CRC check");
    if (type == "IEND") return;
    at += 12 + length;
  }
}

}  // namespace boxcast
