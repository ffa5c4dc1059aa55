// Pack folder I/O: the atomic write and the validating read. Image layout in pack_images.h,
// manifest keys in pack_manifest.cpp.
#include "core/pack.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <random>
#include <sstream>

#include "core/frame_bounds.h"
#include "core/input_error.h"
#include "core/layer_mips.h"
#include "core/pack_manifest.h"

namespace boxcast {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kManifestName = "manifest.json";

std::string randomSuffix() {
  std::random_device device;
  std::ostringstream s;
  s << std::hex << device() << device();
  return s.str();
}

void checkGrid(const PlanarLayers& grid, const char* what) {
  if (grid.resolution < 1 || grid.resolution > kMaxImageSide || grid.layer_count < 2 || grid.layer_count > 8 ||
      grid.layer_count % 2 != 0)
    throw std::invalid_argument(std::string("writePack: ") + what + " resolution or layer count out of range");
}

// The pack with every grid's mips present (built where the caller left them out).
Pack withMips(const Pack& pack) {
  Pack out = pack;
  auto ensure = [](PlanarLayers& grid, int limit) {
    if (grid.resolution > 0 && grid.mips.empty()) buildLayerMips(grid, limit);
  };
  // Atlases keep at least one gutter texel per level: gutter g allows log2(g) + 1 levels.
  auto atlasLimit = [](const TileGrid& t) {
    int levels = 1;
    for (int g = t.gutter, r = t.tile_resolution; g >= 2 && g % 2 == 0 && r % 2 == 0; g /= 2, r /= 2) ++levels;
    return levels;
  };
  const bool animated = out.manifest.animation.has_value();
  ensure(animated ? out.planar_atlas : out.planar, animated ? atlasLimit(out.manifest.animation->planar_tiles) : 0);
  if (out.cube) {
    const int limit = animated ? atlasLimit(out.manifest.animation->cube_tiles) : 0;
    for (PlanarLayers& face : out.cube->faces) ensure(face, limit);
  }
  return out;
}

void writeImages(const fs::path& dir, const Pack& pack) {
  const PlanarLayers& planar = pack.manifest.animation ? pack.planar_atlas : pack.planar;
  if (planar.resolution == 0 && !pack.cube) throw std::invalid_argument("writePack: the pack has no representation");
  if (planar.resolution > 0) checkGrid(planar, "planar");
  std::vector<const PlanarLayers*> faces;
  if (pack.cube)
    for (const PlanarLayers& face : pack.cube->faces) {
      checkGrid(face, "cube");
      faces.push_back(&face);
    }
  // The two representations' files are written side by side: encoding them (zip, deflate) is most
  // of a pack's write time, and every file is written by its own encoder.
  std::future<void> cube;
  if (pack.cube)
    cube = std::async(std::launch::async, [&] {
      writeLayerImages(dir, layerImageNames("cube", pack.cube->layer_count, !pack.cube->faces[0].cap.empty()), faces);
    });
  try {
    if (planar.resolution > 0)
      writeLayerImages(dir, layerImageNames("planar", planar.layer_count, !planar.cap.empty()), {&planar});
  } catch (...) {
    if (cube.valid()) cube.wait();  // its files are in `dir`, which the caller removes
    throw;
  }
  if (cube.valid()) cube.get();
}

void readLevels(const fs::path& dir, const ManifestGrid& g, const std::string& key, std::vector<PlanarLayers*> stack) {
  for (PlanarLayers* grid : stack) grid->mips.assign(g.mip_levels - 1, PlanarLayers{});
  for (int level = 0; level < g.mip_levels; ++level) {
    std::vector<PlanarLayers*> at_level;
    for (PlanarLayers* grid : stack) {
      PlanarLayers& l = level == 0 ? *grid : grid->mips[level - 1];
      l.axis = grid->axis;
      l.resolution = g.resolution >> level;
      l.layer_count = g.layer_count;
      at_level.push_back(&l);
    }
    const std::string field = level == 0 ? key + ".resolution" : key + ".mip_levels (level " + std::to_string(level) + ")";
    readLayerImages(dir, g.names, level, field, at_level);
  }
}

// A bake killed mid-way (kill -9) leaves "<target>.tmp-<pid>-<random>" (or, killed inside the
// swap below, "<target>.old-<pid>-<random>") behind. Such a folder is stale once <pid> is gone:
// removed by the next write into the same target. A live pid's folder may be a concurrent bake.
void removeStaleTemporaries(const fs::path& target) {
  std::error_code error;
  const std::string stem = target.filename().string();
  for (const fs::directory_entry& entry : fs::directory_iterator(target.parent_path(), error)) {
    const std::string name = entry.path().filename().string();
    for (const char* kind : {".tmp-", ".old-"}) {
      const std::string prefix = stem + kind;
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      char* end = nullptr;
      const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
      if (pid <= 0 || *end != '-' || pid == ::getpid()) continue;
      if (fs::exists(fs::path("/proc") / std::to_string(pid), error)) continue;
      fs::remove_all(entry.path(), error);
    }
  }
}

// Puts the complete folder `tmp` at `target`. Linux swaps two directories atomically
// (renameat2 RENAME_EXCHANGE), so the target is always either the old pack or the new one even
// under kill -9; elsewhere (or on a file system that refuses the swap) the old pack is moved aside
// first, which leaves a short window with only "<target>.old-*".
// Two writers of one target (tests baking the same cached pack side by side) may both find it
// missing: the second's rename then fails on the first's folder, and goes on to the swap.
void installFolder(const fs::path& tmp, const fs::path& target, const fs::path& backup) {
  if (!fs::exists(target)) {
    std::error_code error;
    fs::rename(tmp, target, error);
    if (!error) return;
    if (!fs::exists(target)) throw fs::filesystem_error("cannot install the pack", tmp, target, error);
  }
#ifdef RENAME_EXCHANGE
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(tmp);  // now holds the old pack
    return;
  }
#endif
  fs::rename(target, backup);
  try {
    fs::rename(tmp, target);
  } catch (...) {
    fs::rename(backup, target);  // put the old pack back before reporting
    throw;
  }
  fs::remove_all(backup);
}

}  // namespace

void writePack(const fs::path& dir, const Pack& input) {
  const Pack pack = withMips(input);
  fs::path target = fs::absolute(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/pack/"
  const std::string unique = std::to_string(::getpid()) + "-" + randomSuffix();
  const fs::path tmp = target.parent_path() / (target.filename().string() + ".tmp-" + unique);
  const fs::path backup = target.parent_path() / (target.filename().string() + ".old-" + unique);
  fs::create_directories(target.parent_path());
  removeStaleTemporaries(target);
  try {
    fs::create_directories(tmp);
    writeImages(tmp, pack);
    // The manifest goes last: a folder without one is never mistaken for a pack.
    {
      std::ofstream out(tmp / kManifestName);
      out << manifestJson(pack).dump(2) << "\n";
      if (!out.flush()) throw std::runtime_error((tmp / kManifestName).string() + ": write failed");
    }
    installFolder(tmp, target, backup);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
}

namespace {

ParsedManifest readManifestOf(const fs::path& dir) {
  const fs::path manifest_path = dir / kManifestName;
  if (!fs::is_regular_file(manifest_path)) throw InputError(manifest_path, "missing (not a pack folder?)");
  std::error_code error;
  if (fs::file_size(manifest_path, error) > (16u << 20)) throw InputError(manifest_path, "larger than 16 MiB");
  json root;
  try {
    std::ifstream in(manifest_path);
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(manifest_path, std::string("malformed JSON: ") + e.what());
  }
  return parseManifest(manifest_path, root);
}

}  // namespace

PackManifest readPackManifest(const fs::path& dir) { return readManifestOf(dir).pack.manifest; }

Pack readPack(const fs::path& dir) {
  ParsedManifest parsed = readManifestOf(dir);
  Pack& pack = parsed.pack;
  // Names, sizes and limits are all checked by now; only then are pixels read.
  if (parsed.planar.present) readLevels(dir, parsed.planar, "planar", {pack.manifest.animation ? &pack.planar_atlas : &pack.planar});
  if (parsed.cube.present) {
    std::vector<PlanarLayers*> faces;
    for (PlanarLayers& face : pack.cube->faces) faces.push_back(&face);
    readLevels(dir, parsed.cube, "cube", faces);
  }
  deriveFrameBounds(pack);
  return std::move(pack);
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

int findClip(const Animation& animation, const std::string& name) {
  for (size_t c = 0; c < animation.clips.size(); ++c)
    if (animation.clips[c].name == name) return int(c);
  return -1;
}

uint64_t packDiskBytes(const std::filesystem::path& dir) {
  uint64_t bytes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file()) bytes += entry.file_size();
  return bytes;
}

}  // namespace boxcast
