// Rendered images to files (OpenImageIO), written under a temporary name and renamed, so a failed
// write never leaves a partial image.
#pragma once

#include <filesystem>
#include <vector>

#include "runtime/renderer.h"

namespace boxcast {

// Any format OpenImageIO writes 8-bit RGBA to, chosen by extension (.png recommended).
void writeColorImage(const std::filesystem::path& path, const ColorImage& image);
// One-channel float image (EXR), view depth in world units, +inf where nothing was drawn.
void writeDepthImage(const std::filesystem::path& path, uint32_t width, uint32_t height,
                     const std::vector<float>& depth);

}  // namespace boxcast
