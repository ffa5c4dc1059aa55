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
  // Optional (emptyCellDistance, needs empty_cells): per cell, indexed the same way, its chessboard
  // distance in cells to the nearest cell that is not empty (0 for such a cell, at most 255): every
  // cell closer than that is empty. The march skips the samples that land there (raycast.h,
  // skipEmptyPlanarSamples).
  const unsigned char* empty_distance = nullptr;
  // Optional (cellDepthBounds): per cell, indexed the same way, per layer pair of the four texels
  // (the least entry, the greatest exit): (pair 0, pair 1). Filtering is a convex combination, so a
  // depth outside a pair's bounds is outside that pair whatever the filter weights.
  const glm::vec4* depth_bounds = nullptr;
  // Optional (blockDepthBounds): the same bounds over blocks of kBoundsBlock x kBoundsBlock cells,
  // block (bi, bj) holding cells bi * kBoundsBlock - 1 ... (the cells start at -1), row-major with
  // blocksAcross() blocks per row.
  static constexpr int kBoundsBlock = 8;
  const glm::vec4* block_bounds = nullptr;
  int blocksAcross() const { return (width + kBoundsBlock) / kBoundsBlock; }
  int blocksDown() const { return (height + kBoundsBlock) / kBoundsBlock; }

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

// The empty_distance of `cells` (emptyFilterCells of a width x height texture): a two-pass chessboard
// distance transform (Rosenfeld & Pfaltz), capped at 255.
inline std::vector<unsigned char> emptyCellDistance(int width, int height, const std::vector<unsigned char>& cells) {
  const int w = width + 1, h = height + 1;
  std::vector<int> d(cells.size());
  for (size_t c = 0; c < cells.size(); ++c) d[c] = cells[c] ? 255 : 0;
  const auto at = [&](int i, int j) -> int& { return d[static_cast<size_t>(j) * static_cast<size_t>(w) + static_cast<size_t>(i)]; };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      int& v = at(i, j);
      if (i > 0) v = std::min(v, at(i - 1, j) + 1);
      if (j > 0) {
        v = std::min(v, at(i, j - 1) + 1);
        if (i > 0) v = std::min(v, at(i - 1, j - 1) + 1);
        if (i + 1 < w) v = std::min(v, at(i + 1, j - 1) + 1);
      }
    }
  for (int j = h - 1; j >= 0; --j)
    for (int i = w - 1; i >= 0; --i) {
      int& v = at(i, j);
      if (i + 1 < w) v = std::min(v, at(i + 1, j) + 1);
      if (j + 1 < h) {
        v = std::min(v, at(i, j + 1) + 1);
        if (i + 1 < w) v = std::min(v, at(i + 1, j + 1) + 1);
        if (i > 0) v = std::min(v, at(i - 1, j + 1) + 1);
      }
    }
  return std::vector<unsigned char>(d.begin(), d.end());
}

// The depth_bounds of a width x height texture of layer pairs (entry, exit, entry, exit).
inline std::vector<glm::vec4> cellDepthBounds(int width, int height, const glm::vec4* texels) {
  const auto at = [&](int i, int j) {
    return texels[static_cast<size_t>(std::clamp(j, 0, height - 1)) * width + std::clamp(i, 0, width - 1)];
  };
  std::vector<glm::vec4> bounds(static_cast<size_t>(width + 1) * static_cast<size_t>(height + 1));
  for (int j = -1; j < height; ++j)
    for (int i = -1; i < width; ++i) {
      glm::vec4 b(3.0e38f, -3.0e38f, 3.0e38f, -3.0e38f);
      for (const glm::vec4& t : {at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)})
        b = glm::vec4(std::min(b.x, t.x), std::max(b.y, t.y), std::min(b.z, t.z), std::max(b.w, t.w));
      bounds[static_cast<size_t>(j + 1) * static_cast<size_t>(width + 1) + static_cast<size_t>(i + 1)] = b;
    }
  return bounds;
}

// The block_bounds of a texture from its depth_bounds (cellDepthBounds).
inline std::vector<glm::vec4> blockDepthBounds(const LayerTexture& tex, const std::vector<glm::vec4>& cells) {
  const int side = LayerTexture::kBoundsBlock, across = tex.blocksAcross(), down = tex.blocksDown();
  std::vector<glm::vec4> blocks(static_cast<size_t>(across) * static_cast<size_t>(down),
                                glm::vec4(3.0e38f, -3.0e38f, 3.0e38f, -3.0e38f));
  for (int j = 0; j <= tex.height; ++j)
    for (int i = 0; i <= tex.width; ++i) {
      const glm::vec4& c = cells[static_cast<size_t>(j) * static_cast<size_t>(tex.width + 1) + static_cast<size_t>(i)];
      glm::vec4& b = blocks[static_cast<size_t>(j / side) * static_cast<size_t>(across) + static_cast<size_t>(i / side)];
      b = glm::vec4(std::min(b.x, c.x), std::max(b.y, c.y), std::min(b.z, c.z), std::max(b.w, c.w));
    }
  return blocks;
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
