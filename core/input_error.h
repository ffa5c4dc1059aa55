// Errors in what a user gave us (a mesh, a pack, a scene, a flag). The message always starts with
// the file (or flag) it is about, so the command line can print it as one line and exit non-zero.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace boxcast {

class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace boxcast
