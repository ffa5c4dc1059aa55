// STL pre-checks: a binary STL (84-byte header, 50 bytes per triangle) states its triangle count,
// which is checked against the file's size, and its coordinates are checked for NaN and Inf.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "baker/format_checks.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

// OpenMesh's STL reader merges equal points through an ordered map, and NaN compares equal to
// everything there, so a NaN vertex silently becomes another vertex. Binary STL (84-byte header,
// 50 bytes per triangle) is scanned for non-finite coordinates before OpenMesh sees it.
bool binaryStlHasNonFinite(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header)) return false;
  uint32_t count;
  std::memcpy(&count, header + 80, 4);
  if (std::filesystem::file_size(path) != 84 + 50ull * count) return false;  // ASCII STL
  char facet[50];
  for (uint32_t t = 0; t < count && in.read(facet, sizeof facet); ++t)
    for (int c = 3; c < 12; ++c) {  // skip the stored normal: only the vertices matter
      float value;
      std::memcpy(&value, facet + 4 * c, 4);
      if (!std::isfinite(value)) return true;
    }
  return false;
}

// A binary STL states its triangle count; a file shorter than it says is truncated (OpenMesh
// would read what is there, or fall back to ASCII and fail with no word on why).
void checkStlSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header) || std::string(header, 5) == "solid") return;
  uint32_t count;
  std::memcpy(&count, header + 80, 4);
  const auto size = std::filesystem::file_size(path);
  if (size < 84 + 50ull * count)
    throw InputError(path, "binary STL header claims " + std::to_string(count) +
                               " triangles, the file holds " + std::to_string((size - 84) / 50));
}

}  // namespace

void checkStl(const std::filesystem::path& path) {
  checkStlSize(path);
  if (binaryStlHasNonFinite(path)) throw InputError(path, "vertex with NaN or infinite coordinates");
}

}  // namespace boxcast
