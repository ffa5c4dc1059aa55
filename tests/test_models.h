// Debian's assimp-testmodels, read where the package installs them (the front door installs it;
// BOXCAST_ASSIMP_MODELS points elsewhere): real assets with materials, textures and rigs, never
// committed. A missing model is a failed test, not a skipped one.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace boxcast::test {

inline std::filesystem::path assimpModelsRoot() {
  const char* root = std::getenv("BOXCAST_ASSIMP_MODELS");
  return root && *root ? std::filesystem::path(root) : std::filesystem::path("/usr/share/assimp/models");
}

// `relative` under the models' root; throws when it is not there (the package is missing).
inline std::filesystem::path assimpModel(const std::string& relative) {
  const std::filesystem::path path = assimpModelsRoot() / relative;
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path.string() + ": missing (install Debian's assimp-testmodels)");
  return path;
}

}  // namespace boxcast::test
