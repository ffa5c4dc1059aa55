// C++ only: the CPU stand-in for a sampler2D of planar depth layers, with the GPU's sampling rules
// (texel centres at (i+0.5)/R, bilinear, clamp to edge), so the shared march runs unchanged.
#ifndef BOXCAST_CPU_LAYER_TEXTURE_H
#define BOXCAST_CPU_LAYER_TEXTURE_H

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast::shader {

// A texel whose layer pairs are all empty: (entry 1, exit 0), which no depth lies inside.
inline constexpr glm::vec4 kEmptyLayerTexel{1.0f, 0.0f, 1.0f, 0.0f};

struct LayerTexture {
  int width = 0;
  int height = 0;
  const glm::vec4* texels = nullptr;  // width * height RGBA, row j at texels[j * width]
  // Optional (emptyFilterCells): (width + 1) x (height + 1) flags, cell (i, j) for i in -1..width-1
  // at [(j + 1) * (width + 1) + i + 1], set where the four texels a bilinear fetch at cell (i, j)
  // reads (after clamping) are all empty. Most of a march's samples land in such cells, and
  // sampleLayers answers them without fetching; see there.
  const unsigned char* empty_cells = nullptr;

  glm::vec4 fetch(int i, int j) const {
    i = std::clamp(i, 0, width - 1);
    j = std::clamp(j, 0, height - 1);
    return texels[static_cast<size_t>(j) * width + i];
  }
};

inline glm::vec4 sampleLayers(const LayerTexture& tex, glm::vec2 uv) {
  const float x = uv.x * static_cast<float>(tex.width) - 0.5f;
  const float y = uv.y * static_cast<float>(tex.height) - 0.5f;
  const float x0 = std::floor(x);
  const float y0 = std::floor(y);
  const float fx = x - x0;
  const float fy = y - y0;
  const int i = static_cast<int>(x0);
  const int j = static_cast<int>(y0);
  // Filtering four empty texels gives exactly (1, 0, 1, 0): the entries are (1 - f) + f, which
  // rounds to 1 for every f in [0, 1], and the exits 0. The shortcut changes nothing but the time.
  if (tex.empty_cells && i >= -1 && i < tex.width && j >= -1 && j < tex.height &&
      tex.empty_cells[static_cast<size_t>(j + 1) * static_cast<size_t>(tex.width + 1) + static_cast<size_t>(i + 1)])
    return kEmptyLayerTexel;
  const glm::vec4 top = glm::mix(tex.fetch(i, j), tex.fetch(i + 1, j), fx);
  const glm::vec4 bottom = glm::mix(tex.fetch(i, j + 1), tex.fetch(i + 1, j + 1), fx);
  return glm::mix(top, bottom, fy);
}

// The empty_cells flags of `texels` (width * height RGBA), for LayerTexture::empty_cells.
inline std::vector<unsigned char> emptyFilterCells(int width, int height, const glm::vec4* texels) {
  const auto empty = [&](int i, int j) {
    i = std::clamp(i, 0, width - 1);
    j = std::clamp(j, 0, height - 1);
    return texels[static_cast<size_t>(j) * width + i] == kEmptyLayerTexel;
  };
  std::vector<unsigned char> cells(static_cast<size_t>(width + 1) * static_cast<size_t>(height + 1));
  for (int j = -1; j < height; ++j)
    for (int i = -1; i < width; ++i)
      cells[static_cast<size_t>(j + 1) * static_cast<size_t>(width + 1) + static_cast<size_t>(i + 1)] =
          empty(i, j) && empty(i + 1, j) && empty(i, j + 1) && empty(i + 1, j + 1);
  return cells;
}

// The CPU stand-in for the cube map's sampler2DArray (cube_raycast.h): six faces, each sampled
// with its own bilinear + clamp-to-edge, never across a seam (the GLSL side does the same, so the
// two agree exactly; seamless samplerCube filtering would differ by at most one texel's change).
// For an animation atlas every face is the whole atlas; the tile transform picks the frame.
struct CubeLayerTexture {
  LayerTexture faces[6];  // +X, -X, +Y, -Y, +Z, -Z
};

inline glm::vec4 sampleCubeLayers(const CubeLayerTexture& tex, int face, glm::vec2 uv) {
  return sampleLayers(tex.faces[std::clamp(face, 0, 5)], uv);
}

}  // namespace boxcast::shader

#endif
