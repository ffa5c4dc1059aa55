// Animation atlases (core/pack.h TileGrid), shared by the shader and the C++ side.
//
// Frame f lies in tile (f % columns, f / columns) of a square atlas of columns x columns tiles,
// each tile_resolution texels plus `gutter` replicated edge texels on every side, so the atlas is
// columns * (tile_resolution + 2 * gutter) texels wide and high. A tile's uv [0,1]^2 maps onto its
// inner tile_resolution texels; bilinear filtering at uv 0 or 1 reads the gutter, which repeats the
// edge texel, so it never reads a neighbouring frame (mip level k keeps gutter >> k >= 1 texels).
#ifndef BOXCAST_ANIMATION_H
#define BOXCAST_ANIMATION_H

#include "glsl_cpp.h"

BC_BEGIN

// The affine map of frame `frame`'s tile: atlas_uv = t.zw + tile_uv * t.xy.
BC_INLINE vec4 animationTileTransform(int frame, int columns, float tile_resolution, float gutter) {
  float pitch = tile_resolution + 2.0f * gutter;
  float atlas = float(columns) * pitch;
  int column = frame % columns;
  int row = frame / columns;
  float scale = tile_resolution / atlas;
  return vec4(scale, scale, (float(column) * pitch + gutter) / atlas, (float(row) * pitch + gutter) / atlas);
}

// Atlas uv of in-tile uv (clamped to the tile) for frame `frame` (0 <= frame < columns * columns).
BC_INLINE vec2 animationAtlasUv(int frame, vec2 tile_uv, int columns, float tile_resolution, float gutter) {
  vec4 t = animationTileTransform(frame, columns, tile_resolution, gutter);
  return vec2(t.z, t.w) + clamp(tile_uv, vec2(0.0f), vec2(1.0f)) * vec2(t.x, t.y);
}

// a mod n in [0, n) for any sign of a (GLSL leaves % of negative operands undefined).
// Exact for every int: only non-negative operands reach %, and -(a + 1) cannot overflow.
BC_INLINE int positiveMod(int a, int n) {
  if (a >= 0) return a % n;
  return n - 1 - (-(a + 1)) % n;
}

// Whole seconds W = high * 2^24 + low modulo n (n >= 1), exactly: the frame uniforms carry W in
// two floats (FrameUniforms::time), because one float holds whole numbers exactly only up to 2^24
// (194 days), and wrapping W there would jump the animation unless 2^24 were a multiple of n.
// Requires n <= 65536 (what the pack format allows), so the product fits 32 bits unsigned.
BC_INLINE int wholeSecondsModulo(int high, int low, int n) {
  uint h = uint(positiveMod(high, n));
  uint r = uint(16777216 % n);
  return int((h * r + uint(positiveMod(low, n))) % uint(n));
}

// The frame shown at global time T = time_whole_s + time_fraction_s (whole seconds as an int >= 0,
// fraction in [0,1)) plus a per-instance phase in seconds, playing frames_per_second (a whole
// number) frames a second, looping over frame_count frames: floor((T + phase) * fps) mod count.
//
// Why split time: a float time of 10^6 s resolves only 1/16 s, so float(T) * fps drifts frames
// after hours. Here the whole seconds are reduced modulo the frame count in exact integer
// arithmetic before anything is scaled ((s mod n) * fps mod n), and only the fraction plus the
// phase (both small) go through floating point, so the error does not grow with T.
// Requires frame_count * frames_per_second < 2^31 and |phase_s| * fps < 2^23.
BC_INLINE int animationFrame(int time_whole_s, float time_fraction_s, float phase_s, int frame_count,
                             int frames_per_second) {
  int n = max(frame_count, 1);
  int whole_frames = positiveMod(positiveMod(time_whole_s, n) * frames_per_second, n);
  int fraction_frames = int(floor((time_fraction_s + phase_s) * float(frames_per_second)));
  return positiveMod(whole_frames + positiveMod(fraction_frames, n), n);
}

BC_END

#endif
