#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace boxcast::cli {

// "boxcast 0.1", "revision <git describe>", "vulkan device <name>" on three lines.
std::string versionText();
// Adds --version to `app` and to each of its subcommands, theirs, and so on.
void addVersionFlag(CLI::App& app);

}  // namespace boxcast::cli
