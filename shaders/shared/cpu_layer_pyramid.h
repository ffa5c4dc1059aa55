// C++ only: the min/max bound pyramid that the empty-space skip (raycast.h, marchPlanarSkip)
// traverses, built once here for both sides: runtime/gpu_assets.cpp uploads it as mip levels
// 1.. of the planar depth image (level 0 stays the layers the march samples), and the CPU
// reference samples the very same values through LayerPyramid.
//
// Why not the pack's own mips (core/layer_mips.h): those bound each texel's 2x2 children, but the
// march samples *bilinearly*, and a bilinear sample mixes four texels, among them inverted
// (empty) ones whose mirrored values are not in any covered child's interval. The pyramid here
// bounds what bilinear filtering can return, so the skip is exact, not approximately right:
//
//   - bilinear cell c = (ci, cj) is the square of sample positions x = uv * R - 0.5 in
//     [ci, ci+1) x [cj, cj+1); its samples mix texels (ci..ci+1, cj..cj+1), clamped to the image;
//   - for pair k (RG = 0, BA = 1), a sample is (e, x) = sum w_i (e_i, x_i) with w_i >= 0 summing
//     to 1, so e >= min e_i and x <= max x_i: no depth outside [min e_i, max x_i] (over all four
//     texels, inverted ones included) is ever inside. If all four are inverted (e_i > x_i) then
//     e - x = sum w_i (e_i - x_i) > 0 and no depth at all is inside: the cell is empty for pair k;
//   - level 1 texel (i, j) bounds bilinear cells [2i, 2i+2) x [2j, 2j+2), level L the 2^L x 2^L
//     cells below it (the union of its children: min of the lows, max of the highs, empty
//     children left out). Positions before the first cell (x in [-0.5, 0), where the sampler
//     clamps) read texel 0 only, a subset of cell 0, so clamping the cell index is conservative;
//   - values are rounded outwards to half floats (lows down, highs up), so the GPU image holds
//     exactly these bounds.
//
// Texel layout: (lo0, hi0, lo1, hi1); an empty pair is (kPyramidEmptyLo, kPyramidEmptyHi), which
// min/max leave out and every depth test fails. Levels are made while the resolution is even.
#ifndef BOXCAST_CPU_LAYER_PYRAMID_H
#define BOXCAST_CPU_LAYER_PYRAMID_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>

#include "cpu_layer_texture.h"

namespace boxcast::shader {

inline constexpr float kPyramidEmptyLo = 4.0f;  // exact in half float
inline constexpr float kPyramidEmptyHi = -4.0f;

struct LayerPyramid {
  // levels[0] is the layer image itself (level 0; the skip reads only its size); levels[L] for
  // L >= 1 the bounds described above, row-major, sizes[L] texels.
  std::vector<std::vector<glm::vec4>> levels;
  std::vector<glm::ivec2> sizes;
};

inline int pyramidLevels(const LayerPyramid& p) { return static_cast<int>(p.sizes.size()); }
inline glm::ivec2 pyramidSize(const LayerPyramid& p, int level) { return p.sizes[size_t(level)]; }
inline glm::vec4 fetchPyramid(const LayerPyramid& p, glm::ivec2 c, int level) {
  const glm::ivec2 s = p.sizes[size_t(level)];
  c = glm::clamp(c, glm::ivec2(0), s - 1);
  return p.levels[size_t(level)][size_t(c.y) * size_t(s.x) + size_t(c.x)];
}

// The nearest half float at or below (down) / at or above (up) v, as a float.
inline float halfRounded(float v, bool up) {
  uint16_t h = uint16_t(glm::packHalf1x16(v));
  const float f = glm::unpackHalf1x16(h);
  if (up ? f >= v : f <= v) return f;
  // One half ulp towards the wanted side: magnitude bits up or down depending on the sign.
  const bool negative = (h & 0x8000u) != 0;
  const bool magnitude_up = up != negative;
  if (magnitude_up) {
    h = uint16_t(h + 1);
  } else if ((h & 0x7fffu) == 0) {
    h = uint16_t(up ? 0x0001u : 0x8001u);  // through zero
  } else {
    h = uint16_t(h - 1);
  }
  return glm::unpackHalf1x16(h);
}

// Builds the pyramid of a width x height layer image whose texels are given exactly as the GPU
// samples them (half-quantised). Levels 1.. exist while both sides stay even.
inline LayerPyramid buildLayerPyramid(int width, int height, const glm::vec4* texels) {
  LayerPyramid p;
  p.sizes.push_back({width, height});
  p.levels.emplace_back();  // level 0: the image itself, not copied
  if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0) return p;
  auto fetch = [&](int i, int j) {
    i = std::clamp(i, 0, width - 1);
    j = std::clamp(j, 0, height - 1);
    return texels[size_t(j) * size_t(width) + size_t(i)];
  };
  // Bounds of every bilinear cell, then level 1 from 2x2 of them.
  std::vector<glm::vec4> cells(size_t(width) * size_t(height));
  for (int cj = 0; cj < height; ++cj)
    for (int ci = 0; ci < width; ++ci) {
      glm::vec4 b(kPyramidEmptyLo, kPyramidEmptyHi, kPyramidEmptyLo, kPyramidEmptyHi);
      const glm::vec4 t[4] = {fetch(ci, cj), fetch(ci + 1, cj), fetch(ci, cj + 1), fetch(ci + 1, cj + 1)};
      for (int k = 0; k < 2; ++k) {
        bool any_covered = false;
        float lo = t[0][2 * k], hi = t[0][2 * k + 1];
        for (const glm::vec4& v : t) {
          any_covered = any_covered || v[2 * k] <= v[2 * k + 1];
          lo = std::min(lo, v[2 * k]);
          hi = std::max(hi, v[2 * k + 1]);
        }
        if (any_covered) {
          b[2 * k] = lo;
          b[2 * k + 1] = hi;
        }
      }
      cells[size_t(cj) * size_t(width) + size_t(ci)] = b;
    }
  auto reduce = [](const std::vector<glm::vec4>& child, glm::ivec2 child_size) {
    const glm::ivec2 s = child_size / 2;
    std::vector<glm::vec4> parent(size_t(s.x) * size_t(s.y));
    for (int j = 0; j < s.y; ++j)
      for (int i = 0; i < s.x; ++i) {
        glm::vec4 b(kPyramidEmptyLo, kPyramidEmptyHi, kPyramidEmptyLo, kPyramidEmptyHi);
        for (int c = 0; c < 4; ++c) {
          const glm::vec4& v = child[size_t(2 * j + (c >> 1)) * size_t(child_size.x) + size_t(2 * i + (c & 1))];
          b.x = std::min(b.x, v.x);
          b.y = std::max(b.y, v.y);
          b.z = std::min(b.z, v.z);
          b.w = std::max(b.w, v.w);
        }
        parent[size_t(j) * size_t(s.x) + size_t(i)] = b;
      }
    return parent;
  };
  glm::ivec2 size(width, height);
  std::vector<glm::vec4> level = reduce(cells, size);
  size /= 2;
  while (true) {
    for (glm::vec4& b : level) {
      b = glm::vec4(halfRounded(b.x, false), halfRounded(b.y, true), halfRounded(b.z, false), halfRounded(b.w, true));
    }
    p.sizes.push_back(size);
    p.levels.push_back(level);
    if (size.x < 2 || size.y < 2 || size.x % 2 != 0 || size.y % 2 != 0) break;
    level = reduce(level, size);
    size /= 2;
  }
  return p;
}

inline LayerPyramid buildLayerPyramid(const LayerTexture& level0) {
  return buildLayerPyramid(level0.width, level0.height, level0.texels);
}

}  // namespace boxcast::shader

#endif
