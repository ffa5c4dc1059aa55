// A 5 x 7 pixel font for labels in images the tools write (the contact sheet), so that a picture
// says what it shows without a font library. Upper-case letters, digits and a little punctuation;
// lower case is drawn upper case, anything else as a box.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace boxcast::cli {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

// Draws `text` into an RGBA8 image (`width` pixels a row) with its top-left corner at (x, y),
// `scale` pixels per font pixel; clipped to the image.
void drawText(std::vector<uint8_t>& rgba, uint32_t width, uint32_t height, int x, int y, const std::string& text,
              const uint8_t colour[4], int scale = 1);

// The width in pixels drawText takes for `text`.
inline int textWidth(const std::string& text, int scale = 1) {
  return static_cast<int>(text.size()) * kGlyphAdvance * scale;
}

}  // namespace boxcast::cli
