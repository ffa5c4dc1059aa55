// Entry points shared by the libFuzzer targets (tests/fuzz/fuzz_*.cpp) and the regression test
// that replays every saved crash in the normal build (tests/unit/test_fuzz_regressions.cpp).
//
// Each entry feeds bytes to one front end that takes user input. boxcast::InputError is the
// expected answer to bad input and is swallowed; anything else (another exception, a crash, a
// sanitizer report) escapes and is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "baker/mesh_loader.h"
#include "baker/rig_import.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "scene/scene.h"

namespace boxcast::fuzz {

namespace fs = std::filesystem;

// One scratch folder per process (fuzzers run in parallel jobs), reused by every input and removed
// when the process exits normally (runs that end in a finding leave it, with the input, behind).
inline const fs::path& scratch() {
  struct Folder {
    fs::path path = fs::temp_directory_path() / ("boxcast_fuzz_" + std::to_string(::getpid()));
    Folder() { fs::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

inline void writeBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Runs `body`; an InputError is the expected outcome for bad input.
template <typename Body>
bool expectInputErrorOrSuccess(Body&& body) {
  try {
    body();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

// Mesh front end: the first byte picks the extension, the rest is the file.
inline void fuzzMeshLoader(const uint8_t* data, size_t size) {
  static constexpr const char* kExtensions[] = {".obj", ".ply", ".off", ".stl"};
  if (size == 0) return;
  const fs::path path = scratch() / (std::string("mesh") + kExtensions[data[0] % 4]);
  writeBytes(path, std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  expectInputErrorOrSuccess([&] { loadMesh(path); });
  fs::remove(path);
}

// The assimp import path (baker/asset_import.h) and the rig import beside it (baker/rig_import.h:
// glTF animations and skins read by boxcast, MD2 headers, assimp's bones and keys), then a pose of
// every clip: the first byte picks the format, the rest is the file, read with nothing beside it
// (a buffer or texture it names is missing, as it may be).
inline void fuzzAssetImport(const uint8_t* data, size_t size) {
  static constexpr const char* kExtensions[] = {".gltf", ".glb", ".fbx", ".dae", ".3ds", ".x", ".3mf", ".zae", ".md2"};
  if (size == 0) return;
  const fs::path path = scratch() / (std::string("asset") + kExtensions[data[0] % 9]);
  writeBytes(path, std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  expectInputErrorOrSuccess([&] { loadMesh(path); });
  expectInputErrorOrSuccess([&] {
    const Rig rig = importRig(path, false);
    for (size_t c = 0; c < rig.clips.size(); ++c)
      for (double t : {0.0, 0.5 * rig.clips[c].duration_s, rig.clips[c].duration_s})
        posedPositions(rig, samplePose(rig, c, t));
  });
  fs::remove(path);
}

// A small valid pack (4x4 texels, 4 layers), written once per process; the fuzzers overwrite one
// of its files and read it back.
inline const fs::path& validPack() {
  static const fs::path dir = [] {
    Pack pack;
    pack.manifest.source_mesh = "fuzz.obj";
    pack.manifest.source_hash = "0123456789abcdef";
    pack.manifest.settings = "planar r=4 l=4 axis=z";
    pack.manifest.settings_hash = fnv1a64Hex(pack.manifest.settings.data(), pack.manifest.settings.size());
    pack.manifest.box = {glm::vec3(-1.0f), glm::vec3(1.0f)};
    pack.planar.axis = 2;
    pack.planar.resolution = 4;
    pack.planar.layer_count = 4;
    for (int t = 0; t < 16; ++t) {
      const float layers[4] = {0.25f, 0.75f, 1.0f, 0.0f};
      for (float l : layers) pack.planar.depth.push_back(l);
      for (int l = 0; l < 4; ++l) pack.planar.normal.emplace_back(0.0f, 0.0f, l % 2 ? 1.0f : -1.0f);
    }
    const fs::path d = scratch() / "valid_pack";
    writePack(d, pack);
    return d;
  }();
  return dir;
}

// A copy of the valid pack in which `file` holds `bytes`.
inline fs::path packWith(const std::string& file, std::string_view bytes) {
  const fs::path dir = scratch() / "fuzzed_pack";
  fs::remove_all(dir);
  fs::copy(validPack(), dir);
  writeBytes(dir / file, bytes);
  return dir;
}

// Pack loader, manifest text.
inline void fuzzPackManifest(const uint8_t* data, size_t size) {
  const fs::path dir = packWith("manifest.json", std::string_view(reinterpret_cast<const char*>(data), size));
  expectInputErrorOrSuccess([&] { readPack(dir); });
}

// Pack loader, image bytes: the first byte picks the image (the depth EXR or a normal PNG).
inline void fuzzPackImages(const uint8_t* data, size_t size) {
  if (size == 0) return;
  static constexpr const char* kImages[] = {"planar_depth.exr", "planar_normal_0.png", "planar_normal_3.png"};
  const fs::path dir =
      packWith(kImages[data[0] % 3], std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  expectInputErrorOrSuccess([&] { readPack(dir); });
}

// Scene loader: the bytes are the scene file's text.
inline void fuzzScene(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expectInputErrorOrSuccess([&] { parseScene(text, "fuzz_scene.json"); });
}

}  // namespace boxcast::fuzz
