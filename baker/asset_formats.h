// The asset formats `bake` reads, listed once: the loader dispatches on this table, `bake --help`
// and docs/COMMANDS.md list it, and a library bake (`bake DIR/`) picks the files it names.
#pragma once

#include <filesystem>
#include <span>
#include <string>

namespace boxcast {

enum class AssetReader { open_mesh, assimp };

struct AssetFormat {
  const char* extension;  // lower case, with the dot: ".glb"
  const char* name;       // what a person calls it: "glTF 2.0 (binary)"
  AssetReader reader;
};

// Every format, the research formats (OpenMesh, with the checks of format_checks.h) first.
std::span<const AssetFormat> assetFormats();

// The format of `path` by its extension (case-insensitive), or nullptr when boxcast does not read it.
const AssetFormat* assetFormatOf(const std::filesystem::path& path);

// One line listing the formats by name and extension, for `bake --help` and error messages.
std::string assetFormatList();

}  // namespace boxcast
