// What `inspect` prints for a person: one pack's summary, or a table of a folder of packs, each
// figure of the bake report marked ok or warn against the accuracy bar (core/accuracy_bar.h).
#pragma once

#include <filesystem>
#include <string>

#include "core/pack.h"

namespace boxcast::cli {

// "1.30 MiB", "812.0 KiB", "512 B".
std::string humanBytes(uint64_t bytes);

// The summary of the pack read from `dir`: representations (resolution, layers, axis or centre,
// bytes on disk and on the GPU), animation, the source mesh's triangles and file size beside the
// pack's, the surface, the report's figures marked ok / warn, what `auto` draws, the settings.
std::string packSummary(const std::filesystem::path& dir, const Pack& pack);

// True where `dir` holds no pack itself but packs one level down (a batch bake's folder).
bool isFolderOfPacks(const std::filesystem::path& dir);

// One row per pack of the folder (sorted by name): representations, sizes, what `auto` draws, its
// worst-view IoU and holes, bytes on disk and on the GPU, and ok / warn against the bar.
std::string folderTable(const std::filesystem::path& dir);

}  // namespace boxcast::cli
