// The linear searches' leap over empty space on a planar pack (GPU): part of raycast.h, which
// includes it before the planar searches (volume_search.h calls it as VS_FIRST_SAMPLE).
//
// Before the linear search, the bound pyramid (cpu_layer_pyramid.h: mip levels 1.. of the depth
// image) says how many of its first samples are sure to be outside: while the ray is in pyramid
// cells whose bounds leave its depth outside both pairs, no filtered sample can be inside. The
// search then starts after the last such sample, which it fetches for the bracket's outside end.
// So it takes the same samples to the same bracket and the same hit, bit for bit, with fewer
// fetches: the same decisions as the CPU's skip (skipEmptyPlanarSamples), which reads bounds of
// its own. Unlike the min/max skip (planar_skip.h), which walks the pyramid's levels cell by cell
// to an exact hit, the leap walks one level before the search and leaves the search's loop as it
// is, so the lanes of a SIMD group stay in step.
#ifndef BOXCAST_PLANAR_LEAP_H
#define BOXCAST_PLANAR_LEAP_H

// The size of pyramid level `level` of a level-0 size res0 (levels exist while both sides stay
// even, so this is exact). Not textureSize(tex, level): on lavapipe a level that differs between
// the lanes of a SIMD group (it does: each ray walks its own levels) gave some lanes another
// lane's size, which sent the walk into cells off the ray.
BC_INLINE ivec2 levelSize(ivec2 res0, int level) { return ivec2(res0.x >> level, res0.y >> level); }

// The part of [t0, t1] where the depth za + t dz lies in [lo, hi] (widened by kSkipSlack), as
// (start, end); start > end when there is none (an empty pair, lo > hi, has none).
BC_INLINE vec2 depthSpan(float za, float dz, float lo, float hi, float t0, float t1) {
  if (!(lo <= hi)) return vec2(2.0f, -1.0f);
  lo -= kSkipSlack;
  hi += kSkipSlack;
  if (abs(dz) < 1e-12f) {
    float z = za + t0 * dz;
    return (z >= lo && z <= hi) ? vec2(t0, t1) : vec2(2.0f, -1.0f);
  }
  float ta = (lo - za) / dz;
  float tb = (hi - za) / dz;
  return vec2(max(t0, min(ta, tb)), min(t1, max(ta, tb)));
}

// A leap's pyramid cell spans about this many samples: 2^kLeapLevelsAboveSample samples' travel
// across the image, rounded up to a level. Finer cells leap less far; coarser ones hold more of
// the surface, whose bounds stop the leap.
BC_CONST int kLeapLevelsAboveSample = 2;
// A leap crosses at most this many cells.
BC_CONST int kLeapCells = 8;
// Margin (bilinear cells) kept from a cell's sides: the sampler's own arithmetic may place a
// sample this close to a side in the neighbouring cell.
BC_CONST float kLeapCellMargin = 1e-2f;

// The layer-space ray a -> b in bilinear-cell units of a res0-texel image, through the animation
// tile: x(t) = xa + t dx, where x = atlas uv * res0 - 0.5 (cell c holds x in [c, c + 1)).
BC_INLINE void cellRay(vec4 tile, vec3 a, vec3 b, ivec2 res0, BC_OUT(vec2) xa, BC_OUT(vec2) dx) {
  xa = (vec2(tile.z, tile.w) + vec2(a.x, a.y) * vec2(tile.x, tile.y)) * vec2(res0) - 0.5f;
  dx = (vec2(b.x, b.y) - vec2(a.x, a.y)) * vec2(tile.x, tile.y) * vec2(res0);
}

// The first pyramid level from 1 whose cells are at least `extent` bilinear cells across, or `top`
// (ceil(log2(extent)) in exact integer arithmetic).
BC_INLINE int pyramidLevelSpanning(float extent, int top) {
  int level = 1;
  while (level < top && float(1 << level) < extent) ++level;
  return level;
}

// Where x0 + t d comes within `margin` of the side of the cell [c size, (c+1) size) it moves
// towards, of a row of cells lo..hi; 2 (never, for t <= 1) when it moves away from that side or
// the cell is the row's first or last, which reach past the image (the sampler clamps there).
BC_INLINE float cellExitT(float x0, float d, int c, int lo, int hi, float size, float margin) {
  if (d > 0.0f && c < hi) return (float(c + 1) * size - margin - x0) / d;
  if (d < 0.0f && c > lo) return (float(c) * size + margin - x0) / d;
  return 2.0f;
}

// depthSpan for the leap, with the ray's 1 / dz given (`level`: its depth barely changes, dz below
// 1e-12, where inv_dz is not used): the leap tests two pairs a cell, and a division each was a
// good part of its cost.
BC_INLINE vec2 leapDepthSpan(float za, float dz, float inv_dz, bool level, float lo, float hi, float t0, float t1) {
  if (!(lo <= hi)) return vec2(2.0f, -1.0f);
  lo -= kSkipSlack;
  hi += kSkipSlack;
  if (level) {
    float z = za + t0 * dz;
    return (z >= lo && z <= hi) ? vec2(t0, t1) : vec2(2.0f, -1.0f);
  }
  float ta = (lo - za) * inv_dz;
  float tb = (hi - za) * inv_dz;
  return vec2(max(t0, min(ta, tb)), min(t1, max(ta, tb)));
}

// cellExitT for the leap, with 1 / d given (d = 0 never exits: the condition leaves it out).
BC_INLINE float leapCellExitT(float x0, float d, float inv_d, int c, int lo, int hi, float size, float margin) {
  if (d > 0.0f && c < hi) return (float(c + 1) * size - margin - x0) * inv_d;
  if (d < 0.0f && c > lo) return (float(c) * size + margin - x0) * inv_d;
  return 2.0f;
}

// Samples 0..j of n on the layer-space segment a -> b that are sure to be outside: those outside
// `span` (the volume's sphere, volume_search.h; wholeSpan() for none), and by the pyramid, cell by
// cell along the ray from the span's start (at most kLeapCells, and not past the span), while each
// cell's bounds leave the ray's depth outside both pairs. Returns j + 1, the first sample the
// search must take (0 when none is sure; n + 1 when all are), with t_out and g_out set to what the
// search computes at sample j (one fetch). `pyramid` is depth_layers' (in GLSL the same sampler).
BC_INLINE int leapPlanarSamples(LAYER_TEXTURE depth_layers, LAYER_PYRAMID pyramid, vec4 tile, vec3 a, vec3 b,
                                int n, vec2 span, BC_INOUT(float) t_out, BC_INOUT(float) g_out) {
  float t_from = max(span.x, 0.0f);  // where this cell's sure part starts (its side, with the margin)
  const float t_end = min(span.y, 1.0f);  // past it every sample is sure
  int j = min(int(ceil(t_from * float(n))) - 1, n);  // the last sample sure to be outside so far
  int top = pyramidLevels(pyramid) - 1;
  if (top >= 1 && j < n) {
    ivec2 res0 = pyramidSize(pyramid, 0);
    vec2 xa;
    vec2 dx;
    cellRay(tile, a, b, res0, xa, dx);
    // The level whose cells are about 2^kLeapLevelsAboveSample samples long.
    float per_sample = max(abs(dx.x), abs(dx.y)) / float(n);
    int level = pyramidLevelSpanning(per_sample * float(1 << kLeapLevelsAboveSample), top);
    ivec2 cells = levelSize(res0, level);
    float size = float(1 << level);
    // The loop's divisions, once: by the ray's travel per axis and in depth.
    const vec2 inv_dx = vec2(dx.x != 0.0f ? 1.0f / dx.x : 0.0f, dx.y != 0.0f ? 1.0f / dx.y : 0.0f);
    const float dz = b.z - a.z;
    const bool level_depth = abs(dz) < 1e-12f;
    const float inv_dz = level_depth ? 0.0f : 1.0f / dz;
    vec2 x_from = xa + t_from * dx;
    ivec2 cell = clamp(ivec2(floor(x_from / size)), ivec2(0), cells - ivec2(1));
    if (t_from > 0.0f) {
      // Started inside the segment, the cell's sure part begins past the margin of the sides the
      // ray came in by (as for a neighbour below), where the sampler may still place a sample in
      // the cell behind; the image's outer sides have none.
      if (dx.x > 0.0f && cell.x > 0) t_from = max(t_from, (float(cell.x) * size + kLeapCellMargin - xa.x) * inv_dx.x);
      if (dx.x < 0.0f && cell.x < cells.x - 1) t_from = max(t_from, (float(cell.x + 1) * size - kLeapCellMargin - xa.x) * inv_dx.x);
      if (dx.y > 0.0f && cell.y > 0) t_from = max(t_from, (float(cell.y) * size + kLeapCellMargin - xa.y) * inv_dx.y);
      if (dx.y < 0.0f && cell.y < cells.y - 1) t_from = max(t_from, (float(cell.y + 1) * size - kLeapCellMargin - xa.y) * inv_dx.y);
    }
    for (int k = 0; k < kLeapCells; ++k) {
      // A sample between the last cell's sure part and this one's (within the margin of their
      // side) is not sure: the leap ends before it.
      if (float(j + 1) < t_from * float(n)) break;
      float tx = leapCellExitT(xa.x, dx.x, inv_dx.x, cell.x, 0, cells.x - 1, size, kLeapCellMargin);
      float ty = leapCellExitT(xa.y, dx.y, inv_dx.y, cell.y, 0, cells.y - 1, size, kLeapCellMargin);
      float t_exit = min(min(tx, ty), t_end);
      vec4 bound = fetchPyramidPosed(pyramid, cell, level);
      vec2 s0 = leapDepthSpan(a.z, dz, inv_dz, level_depth, bound.x, bound.y, t_from, t_exit);
      vec2 s1 = leapDepthSpan(a.z, dz, inv_dz, level_depth, bound.z, bound.w, t_from, t_exit);
      float t_limit = t_exit;
      if (s0.x <= s0.y) t_limit = min(t_limit, s0.x);
      if (s1.x <= s1.y) t_limit = min(t_limit, s1.x);
      // Samples strictly before t_limit are sure to be outside; all of them at a span's end before
      // the segment's (what follows is outside the sphere; the segment's own end point is not).
      if (t_limit >= t_end && t_end < 1.0f) return n + 1;
      j = max(j, min(int(ceil(t_limit * float(n))) - 1, n));
      if (t_limit < t_exit || t_exit >= t_end) break;
      // Into the neighbour the ray exits into; its sure part starts past the side's margin.
      bool by_x = tx <= ty;
      float d = by_x ? dx.x : dx.y;
      float side = by_x ? float(d > 0.0f ? cell.x + 1 : cell.x) * size : float(d > 0.0f ? cell.y + 1 : cell.y) * size;
      t_from = (side + (d > 0.0f ? kLeapCellMargin : -kLeapCellMargin) - (by_x ? xa.x : xa.y)) * (by_x ? inv_dx.x : inv_dx.y);
      if (by_x) cell.x += d > 0.0f ? 1 : -1;
      else cell.y += d > 0.0f ? 1 : -1;
    }
  }
  if (j < 1) return 0;
  t_out = float(j) / float(n);
  LayerSample s = planarSampleAt(depth_layers, tile, mix(a, b, t_out));
  g_out = insideMargin(s.layers, s.depth);
  return j + 1;
}

#endif
