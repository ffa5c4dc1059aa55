// The flags of the scene-running commands (render, demo), parsed into the scene runner's options
// (scene_runner/scene_runner.h, the library that runs them).
#pragma once

#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "scene_runner/scene_runner.h"

namespace boxcast::cli {

using boxcast::checkSceneRunFlags;
using boxcast::framePath;
using boxcast::runScene;
using boxcast::SceneRunOptions;

// --width and --height (the image's size in pixels) into `width` and `height`. Returns the two
// options, for a command that tells a given size from its default (->count()).
std::pair<CLI::Option*, CLI::Option*> addImageSizeFlags(CLI::App* cmd, int& width, int& height);

// The flags every scene-running command shares: --out (its help text `out_help`, which names the
// command's default), --depth-out, --window, --screenshot, --stats, --stats-json,
// --count-fragments, --no-depth-output, --frag-depth, --occlusion-batches. Returns --frames, whose
// default differs per command (the caller checks ->count()).
CLI::Option* addSceneRunFlags(CLI::App* cmd, SceneRunOptions& run, const std::string& out_help);

}  // namespace boxcast::cli
