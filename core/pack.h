// The asset pack: a folder with manifest.json and the images of each representation.
//
//   manifest.json          format version, hashes, box, per representation its settings and files
//   planar_depth.exr       RGBA float (half or better): layers 0..3 (see planar_layers.h)
//   planar_normal_L.png    RGB8 per layer L: normal * 0.5 + 0.5 (model space)
//
// Packs are written under a temporary name beside the target and renamed when complete, so an
// interrupted bake never leaves a pack that loads. readPack refuses anything that does not match
// the manifest, with an InputError naming the file and the field.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/box.h"
#include "core/planar_layers.h"

namespace boxcast {

inline constexpr int kPackFormatVersion = 1;

struct PackManifest {
  int format_version = kPackFormatVersion;
  std::string source_mesh;       // path of the mesh as given to the baker
  std::string source_hash;       // FNV-1a 64 of the mesh file's bytes, 16 hex digits
  std::string settings_hash;     // FNV-1a 64 of the canonical bake settings string
  std::string settings;          // the canonical bake settings string, e.g. "planar r=256 l=4 axis=auto"
  Box box;                       // the impostor box in model units (mesh bounds plus padding)
  double lost_surface_fraction = 0.0;  // share of surface crossings dropped by the layer budget
  int max_depth_complexity = 0;        // most surface crossings seen on one bake ray
};

struct Pack {
  PackManifest manifest;
  PlanarLayers planar;
};

// Writes `pack` as the folder `dir` atomically (temporary folder, then rename; an existing pack
// at `dir` is replaced only once the new one is complete).
void writePack(const std::filesystem::path& dir, const Pack& pack);

// Reads and validates a pack folder. Throws InputError("<file>: <field/problem>") on any mismatch.
Pack readPack(const std::filesystem::path& dir);

// FNV-1a 64-bit, as 16 lower-case hex digits. Used for the source and settings hashes.
std::string fnv1a64Hex(const void* data, size_t size);

}  // namespace boxcast
