// Mesh sequences named by a printf pattern, e.g. "fish_%03d.obj": frames 0, 1, ... until the first
// missing file (at least frame 0 must exist).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace boxcast {

// The pattern with `frame` substituted. The pattern must hold exactly one integer conversion,
// %d or %0Nd (N <= 9), and otherwise only %% : anything else is an InputError naming --frames
// (the pattern is never handed to printf, so it cannot read arguments that are not there).
std::string formatFramePath(const std::string& pattern, int frame);

// Frame files 0.. that exist; InputError if frame 0 is missing.
std::vector<std::filesystem::path> sequenceFrames(const std::string& pattern, int max_frames = 4096);

}  // namespace boxcast
