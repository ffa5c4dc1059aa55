#include "core/surface_material.h"

#include <array>
#include <cmath>

namespace boxcast {
namespace {

// Decoded values of every 8-bit code, computed once: a texture sample decodes four texels.
const std::array<float, 256>& decodeTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgbToLinear(float(i) / 255.0f);
    return t;
  }();
  return table;
}

// Vulkan's wrapping of an integer texel coordinate (specification, "Wrapping Operation").
int wrapTexel(int i, int size, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::clamp_to_edge:
      return i < 0 ? 0 : (i >= size ? size - 1 : i);
    case TextureWrap::mirrored_repeat: {
      const int period = ((i % (2 * size)) + 2 * size) % (2 * size) - size;
      const int mirrored = period >= 0 ? period : -(1 + period);
      return size - 1 - mirrored;
    }
    case TextureWrap::repeat:
    default:
      return ((i % size) + size) % size;
  }
}

}  // namespace

float srgbToLinear(float encoded) {
  return encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float linear) {
  return linear <= 0.0031308f ? linear * 12.92f : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

glm::vec3 srgbToLinear(glm::vec3 c) { return {srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z)}; }
glm::vec3 linearToSrgb(glm::vec3 c) { return {linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z)}; }

glm::vec3 AlbedoImage::sampleLinear(glm::vec2 uv, TextureWrap wrap_u, TextureWrap wrap_v) const {
  if (width <= 0 || height <= 0) return glm::vec3(1.0f);
  const std::array<float, 256>& decode = decodeTable();
  // Vulkan's linear filter: texel space, half a texel off, floor for the first of the two texels.
  const float x = uv.x * float(width) - 0.5f;
  const float y = (1.0f - uv.y) * float(height) - 0.5f;
  const float x0 = std::floor(x), y0 = std::floor(y);
  const float fx = x - x0, fy = y - y0;
  const int i = int(x0), j = int(y0);
  auto at = [&](int di, int dj) {
    const size_t k = 4 * (size_t(wrapTexel(j + dj, height, wrap_v)) * size_t(width) + size_t(wrapTexel(i + di, width, wrap_u)));
    return glm::vec3(decode[rgba8[k]], decode[rgba8[k + 1]], decode[rgba8[k + 2]]);
  };
  return glm::mix(glm::mix(at(0, 0), at(1, 0), fx), glm::mix(at(0, 1), at(1, 1), fx), fy);
}

}  // namespace boxcast
