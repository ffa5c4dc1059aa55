// index.json: what a folder of packs (a batch bake's output) holds, so that it is an asset pack a
// scene can name packs from ({"index": "assets/", "name": "rock_03"}) and a person can read.
//
//   {"format": "boxcast pack index", "version": 1,
//    "packs": [{"name", "folder" (relative to the index), "source", "settings",
//               "auto" (the representation `auto` draws), "meets_bar",
//               "report": {"planar": {"silhouette_iou", "hole_fraction", "median_depth_error",
//                                     "lost_surface_fraction", "color_error" (optional)}, "cube": {...}}}]}
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/pack.h"

namespace boxcast {

inline constexpr const char* kPackIndexName = "index.json";

struct PackIndexEntry {
  std::string name;    // unique within the index: the mesh's stem
  std::string folder;  // relative to the index's folder
  std::string source;
  std::string settings;
  std::string automatic;   // "planar" or "cube"
  bool meets_bar = true;   // the representation `auto` draws meets the accuracy bar
  std::vector<RepresentationReport> report;
};

// The entry of the pack at `folder` (relative to the index), from its manifest.
PackIndexEntry packIndexEntry(const std::string& name, const std::string& folder, const PackManifest& manifest);

// Reads `dir`/index.json; throws InputError naming the file and the field on anything malformed,
// and on two entries with one name.
std::vector<PackIndexEntry> readPackIndex(const std::filesystem::path& dir);
// The same of an index file by its own name (a shard's `index.shard-2-of-3.json`); its entries'
// folders are relative to the file's folder.
std::vector<PackIndexEntry> readPackIndexFile(const std::filesystem::path& file);

// Writes `dir`/index.json atomically (a temporary file, then a rename), entries sorted by name.
void writePackIndex(const std::filesystem::path& dir, std::vector<PackIndexEntry> entries);
// The same to the file `file` (its folders relative to the file's folder).
void writePackIndexFile(const std::filesystem::path& file, std::vector<PackIndexEntry> entries);

// Joins index files (the shards of a library bake, `boxcast index merge`) into the entries of one
// index at `out_file`: each entry's folder re-expressed relative to out_file's folder, which must
// hold it. A name in several inputs is one entry if they agree on every field (two runs of one
// shard), else an InputError naming both files and the field; so is one folder under two names.
std::vector<PackIndexEntry> mergePackIndexes(const std::vector<std::filesystem::path>& inputs,
                                             const std::filesystem::path& out_file);

// The folder of the pack called `name` in the index at `dir` (dir / entry.folder), or nullopt.
std::optional<std::filesystem::path> findInPackIndex(const std::filesystem::path& dir, const std::string& name);

}  // namespace boxcast
