// Shared pieces of the boxcast subcommands.
#pragma once

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>

#include "scene_runner/validation_status.h"

namespace boxcast::cli {

// Parses "X,Y,Z" (three finite numbers); throws InputError naming the flag otherwise.
glm::vec3 parseVec3(const std::string& flag, const std::string& text);

// The exit status every command gives for an error that stops it: 2 for anything the user gave
// wrong (InputError), 3 for a Vulkan failure (VulkanError), 1 for an internal failure (anything
// else). errorLine is the one line it prints, starting "boxcast: ".
int exitStatusOf(const std::exception& e);
std::string errorLine(const std::exception& e);

// printf into a string, for the summaries' and reports' lines (at most 511 characters).
template <typename... Args>
std::string format(const char* f, Args... args) {
  char text[512];
  std::snprintf(text, sizeof text, f, args...);
  return text;
}
// Of several failures (a batch bake), the status to exit with: an internal or Vulkan failure
// outranks the user's mistakes, so a script can tell a bug from a bad file.
int worseExitStatus(int a, int b);

// Where the demo keeps baked packs and writes its images: beside the build's tools/ folder.
std::string buildFolder();

// scene_runner/validation_status.h: 0, or 1 after one line when the validation layers reported.
using boxcast::validationStatus;

// Subcommands register their flags on `app` and return what runs them.
using Runner = std::function<int()>;
Runner addBakeCommand(CLI::App& app);
Runner addRenderCommand(CLI::App& app);
Runner addDemoCommand(CLI::App& app);
Runner addInspectCommand(CLI::App& app);
Runner addViewCommand(CLI::App& app);   // tools/cmd_view.cpp
Runner addBenchCommand(CLI::App& app);  // tools/cmd_bench.cpp

}  // namespace boxcast::cli
