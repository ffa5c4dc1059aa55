// manifest.json <-> PackManifest and the sizes of each representation's grids. Internal to core/.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/pack.h"
#include "core/pack_images.h"

namespace boxcast {

// The manifest of `pack` (grids must already carry their mips).
nlohmann::json manifestJson(const Pack& pack);

// A representation as the manifest describes it, before any pixel is read.
struct ManifestGrid {
  bool present = false;
  int resolution = 0, layer_count = 0, mip_levels = 1, faces = 1;
  LayerImageNames names;
};

struct ParsedManifest {
  Pack pack;  // manifest filled; grids sized (resolution, layer_count, axis, cube centre) but empty
  ManifestGrid planar, cube;
};

// Validates every field, every file name and every size limit (kMaxImageSide, kMaxPackBytes).
// Throws InputError("<manifest_path>: field '<name>': <problem>").
ParsedManifest parseManifest(const std::filesystem::path& manifest_path, const nlohmann::json& root);

}  // namespace boxcast
